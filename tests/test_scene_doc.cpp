// docs/scene-format.md is the scene format's reference, which the reader's
// messages point to: each section's table (after its `<!-- keys: NAME -->`
// marker) lists exactly the keys the reader accepts there (scene_keys.h),
// no more and no fewer. And every choice's names there are the reader's.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "scene/names.h"
#include "scene/scene_keys.h"

namespace vks {
namespace {

std::string scene_format_doc() {
  std::ifstream in(VKSCAN_DOCS "/scene-format.md");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The keys in the first column of the table after `marker`: "| `key` | ...".
std::set<std::string> table_keys(const std::string& doc, size_t marker) {
  std::set<std::string> keys;
  std::istringstream lines(doc.substr(doc.find('\n', marker) + 1));
  std::string line;
  bool in_table = false;
  while (std::getline(lines, line)) {
    if (line.rfind("|", 0) != 0) {
      if (in_table) break;
      continue;
    }
    in_table = true;
    const size_t end = line.find("` |", 3);
    if (line.rfind("| `", 0) == 0 && end != std::string::npos) keys.insert(line.substr(3, end - 3));
  }
  return keys;
}

// The NAMEs of every "<!-- keys: NAME -->" marker.
std::set<std::string> marked_sections(const std::string& doc) {
  std::set<std::string> names;
  const std::string open = "<!-- keys: ";
  for (size_t at = doc.find(open); at != std::string::npos; at = doc.find(open, at + 1)) {
    const size_t begin = at + open.size(), end = doc.find(" -->", begin);
    if (end != std::string::npos) names.insert(doc.substr(begin, end - begin));
  }
  return names;
}

TEST(SceneFormatDoc, EveryKeyTheReaderAcceptsIsDocumented) {
  const std::string doc = scene_format_doc();
  ASSERT_FALSE(doc.empty()) << "docs/scene-format.md is missing";
  std::set<std::string> documented_sections = marked_sections(doc);
  for (const SceneSection& s : scene_sections()) {
    const std::string name(s.name);
    const size_t at = doc.find("<!-- keys: " + name + " -->");
    ASSERT_NE(at, std::string::npos) << "no table of the " << name << " section";
    documented_sections.erase(name);
    const std::set<std::string> listed = table_keys(doc, at);
    std::set<std::string> accepted(s.keys.begin(), s.keys.end());
    for (const std::string& k : accepted) EXPECT_TRUE(listed.count(k)) << name << ": '" << k << "' is not documented";
    for (const std::string& k : listed)
      EXPECT_TRUE(accepted.count(k)) << name << ": '" << k << "' is no key the reader accepts";
  }
  EXPECT_TRUE(documented_sections.empty())
      << "a table of a section the reader does not have: " << *documented_sections.begin();
}

TEST(SceneFormatDoc, EveryChoiceNameIsDocumented) {
  const std::string doc = scene_format_doc();
  auto expect_names = [&](const auto& table, const char* what) {
    for (const auto& n : table) {
      std::string quoted(1, '`');  // (not "`" + ...: GCC 12's -Wrestrict false positive)
      quoted += n.name;
      quoted += '`';
      EXPECT_NE(doc.find(quoted), std::string::npos) << what << " '" << n.name << "'";
    }
  };
  expect_names(kShadingNames, "shading");
  expect_names(kCullNames, "cull");
  expect_names(kWireframeNames, "wireframe");
  expect_names(kProjectionNames, "projection");
  expect_names(kTonemapNames, "tonemap");
  expect_names(kTextureFilterNames, "texture_filter");
  expect_names(kAddressNames, "address");
  expect_names(kProceduralNames, "procedural type");
  expect_names(kLightNames, "light type");
  expect_names(kPrototypeNames, "prototype");
  expect_names(kSolverNames, "solver");
}

}  // namespace
}  // namespace vks
