#include "scene/assimp_checks.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace vks {
namespace {

std::vector<std::string> words_of(const std::string& line) {
  std::istringstream in(line);
  return {std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
}

bool is_count(const std::string& w) {
  return !w.empty() &&
         std::all_of(w.begin(), w.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

bool is_number(const std::string& w) {
  char* end = nullptr;
  const double v = std::strtod(w.c_str(), &end);
  return !w.empty() && end == w.c_str() + w.size() && std::isfinite(v);
}

// A count read from a header as text: it may exceed every integer type, so
// it is never cast to one (%.15g prints small counts whole).
std::string count_text(double n) {
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", n);
  return text;
}

// Every element takes a byte or more: a header that claims more than the
// file's bytes would have Assimp allocate them first (a few bytes could
// claim terabytes).
void check_claim(const std::string& path, double claimed, double size) {
  if (claimed > size)
    throw std::runtime_error(path + ": its header claims " + count_text(claimed) + " elements, more than its " +
                             count_text(size) + " bytes hold");
}

// A PLY file's layout as its header declares it.
struct PlyProperty {
  bool list = false;
  int count_bytes = 0, value_bytes = 0;  // a list's count and each value (a scalar's: value_bytes)
};
struct PlyElement {
  std::string name;
  double count = 0;
  std::vector<PlyProperty> properties;
};
struct PlyHeader {
  std::string format;
  std::vector<PlyElement> elements;
  std::streamoff body = 0;  // where the data starts
};

int type_bytes(const std::string& t) {
  static const std::map<std::string, int> bytes = {{"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},
                                                   {"short", 2}, {"ushort", 2},  {"int16", 2},  {"uint16", 2},
                                                   {"int", 4},   {"uint", 4},    {"int32", 4},  {"uint32", 4},
                                                   {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  auto it = bytes.find(t);
  return it == bytes.end() ? 0 : it->second;
}

// The header, line by line up to end_header: `format` on the second line,
// each `property` after its `element`, a face element after the vertices it
// indexes. Free text passes before the first element only (Blender writes
// its comment there without `comment`).
PlyHeader ply_header(const std::string& path, std::ifstream& in) {
  PlyHeader h;
  std::string line;
  bool vertices = false;
  for (int number = 1; number <= 4096 && std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    auto fail = [&](const std::string& why) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + why);
    };
    const std::vector<std::string> w = words_of(line);
    if (number == 1 && line != "ply") fail("not a PLY file (its first line is not 'ply')");
    if (number == 1) continue;
    if (number == 2 && !(w.size() == 3 && w[0] == "format" &&
                         (w[1] == "ascii" || w[1] == "binary_little_endian" || w[1] == "binary_big_endian")))
      fail("expected 'format ascii|binary_little_endian|binary_big_endian VERSION'");
    if (number == 2) h.format = w[1];
    if (number == 2 || w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    for (char c : line)
      if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126)
        fail("a PLY header line that is not text");
    if (w[0] == "end_header") {
      h.body = in.tellg();
      return h;
    }
    if (w[0] == "element" && w.size() == 3 && is_count(w[2])) {
      if (w[1] == "face" && !vertices && w[2] != "0") fail("a face element before the vertex element");
      vertices |= w[1] == "vertex";
      h.elements.push_back({w[1], std::atof(w[2].c_str()), {}});
      continue;
    }
    const bool element = !h.elements.empty();
    if (!element && w[0] != "property" && w[0] != "element" && w[0] != "format") continue;  // free text
    if (element && w[0] == "property" && w.size() == 3 && type_bytes(w[1])) {
      h.elements.back().properties.push_back({false, 0, type_bytes(w[1])});
      continue;
    }
    const bool integer_count = w.size() == 5 && w[2] != "float" && w[2] != "float32" && w[2] != "double" &&
                               w[2] != "float64" && type_bytes(w[2]) != 0;
    if (element && integer_count && w[0] == "property" && w[1] == "list" && type_bytes(w[3])) {
      h.elements.back().properties.push_back({true, type_bytes(w[2]), type_bytes(w[3])});
      continue;
    }
    fail("a malformed PLY header line '" + line + "'");
  }
  throw std::runtime_error(path + ": its PLY header has no end_header");
}

// The longest list a row may hold: more than any polygon a scan or a CAD
// part has, less than a count one byte gone wrong claims.
constexpr double kMaxListLength = 1 << 16;

// An ASCII body: each row of each element one line of numbers, a list's
// count then that many values. A line may end early (Assimp reads what is
// there, as in its own test file issue623.ply), not carry more.
void check_ply_ascii(const std::string& path, const PlyHeader& h, std::ifstream& in) {
  std::string line;
  for (const PlyElement& e : h.elements)
    for (double r = 0; r < e.count; ++r) {
      auto fail = [&](const std::string& why) {
        throw std::runtime_error(path + ": " + e.name + " " + count_text(r) + ": " + why);
      };
      if (!std::getline(in, line)) fail("the file ends before its " + e.name + " elements");
      const std::vector<std::string> w = words_of(line);
      size_t at = 0;
      for (const PlyProperty& p : e.properties) {
        if (at == w.size()) break;
        double n = 1;
        if (p.list) {
          if (!is_count(w[at]) || (n = std::atof(w[at].c_str())) > kMaxListLength)
            fail("a list needs a count up to 65536");
          ++at;
        }
        for (double k = 0; k < n; ++k, ++at)
          if (at >= w.size() || !is_number(w[at])) fail("expected a number where the line has '" + line + "'");
      }
      if (at != w.size()) fail("more numbers than its properties: '" + line + "'");
    }
}

// A binary body: rows of the declared sizes, each list's count read, the
// whole inside the file.
void check_ply_binary(const std::string& path, const PlyHeader& h, std::ifstream& in, double size) {
  const bool big = h.format == "binary_big_endian";
  std::streamoff at = h.body;
  auto fail = [&](const std::string& why) { throw std::runtime_error(path + ": " + why); };
  for (const PlyElement& e : h.elements) {
    const bool fixed = std::none_of(e.properties.begin(), e.properties.end(), [](auto& p) { return p.list; });
    if (fixed) {  // the common case (vertices): one step
      double row = 0;
      for (const PlyProperty& p : e.properties) row += p.value_bytes;
      if (double(at) + row * e.count > size)
        fail("the file ends before its " + count_text(e.count) + " " + e.name + " elements");
      at += std::streamoff(row * e.count);
      continue;
    }
    for (double r = 0; r < e.count; ++r)
      for (const PlyProperty& p : e.properties) {
        uint64_t n = 1;
        if (p.list) {
          unsigned char b[4] = {0, 0, 0, 0};
          in.seekg(at);
          if (!in.read(reinterpret_cast<char*>(b), p.count_bytes))
            fail("the file ends inside its " + e.name + " elements");
          n = 0;
          for (int k = 0; k < p.count_bytes; ++k)
            n |= uint64_t(b[big ? k : p.count_bytes - 1 - k]) << (8 * (p.count_bytes - 1 - k));
          if (double(n) > kMaxListLength)
            fail(e.name + " " + count_text(r) + ": a list of " + std::to_string(n) + " values");
          at += p.count_bytes;
        }
        at += std::streamoff(n) * p.value_bytes;
        if (double(at) > size) fail("the file ends inside its " + e.name + " elements");
      }
  }
}

// The whole PLY file: its header, the elements it claims against its size,
// and its body row by row.
void check_ply(const std::string& path, double size) {
  std::ifstream in(path, std::ios::binary);
  const PlyHeader h = ply_header(path, in);
  double claimed = 0;
  for (const PlyElement& e : h.elements) claimed += e.count;
  check_claim(path, claimed, size);
  if (h.format == "ascii")
    check_ply_ascii(path, h, in);
  else
    check_ply_binary(path, h, in, size);
}

// An OFF file: the keyword (OFF, or a variant ending in it), the vertex,
// face and edge counts (on its line or the next), then the vertices (three
// numbers or more each) and the faces (a vertex count k >= 1, k indices of
// those vertices, then numbers: a color), '#' starting a comment.
void check_off(const std::string& path, double size) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  int number = 0;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(path + ":" + std::to_string(number) + ": " + why);
  };
  auto next = [&](std::vector<std::string>& w) {  // the next line with words
    while (std::getline(in, line)) {
      ++number;
      w = words_of(line.substr(0, line.find('#')));
      if (!w.empty()) return true;
    }
    return false;
  };
  std::vector<std::string> w;
  if (!next(w)) return;  // empty: Assimp says so
  if (w[0].size() >= 3 && w[0].compare(w[0].size() - 3, 3, "OFF") == 0) {
    w.erase(w.begin());
    if (w.empty() && !next(w)) fail("no vertex and face counts after the OFF keyword");
  }
  if (w.size() < 2 || w.size() > 3 || !std::all_of(w.begin(), w.end(), is_count))
    fail("expected the vertex, face and edge counts, not '" + line + "'");
  const double vertices = std::atof(w[0].c_str()), faces = std::atof(w[1].c_str());
  check_claim(path, vertices + faces, size);
  for (double v = 0; v < vertices; ++v) {
    if (!next(w)) fail("the file ends before its " + w[0] + " vertices");
    if (w.size() < 3 || !std::all_of(w.begin(), w.end(), is_number)) fail("a vertex needs three numbers or more");
  }
  for (double f = 0; f < faces; ++f) {
    if (!next(w)) fail("the file ends before its faces");
    const double k = is_count(w[0]) ? std::atof(w[0].c_str()) : 0;
    if (k < 1 || double(w.size()) < 1 + k) fail("a face needs a vertex count k >= 1 and k vertex indices");
    for (size_t i = 1; i < w.size(); ++i) {
      if (double(i) <= k && !(is_count(w[i]) && std::atof(w[i].c_str()) < vertices))
        fail("vertex index '" + w[i] + "' is not one of the " + count_text(vertices) + " vertices");
      if (double(i) > k && !is_number(w[i])) fail("'" + w[i] + "' is not a number");
    }
  }
}

}  // namespace

void check_before_assimp(const std::string& path) {
  std::string ext;
  for (char c : std::filesystem::path(path).extension().string())
    ext += char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".off" && ext != ".ply") return;
  const double size = double(std::filesystem::file_size(path));
  if (size == 0) return;  // Assimp's own message says the file is empty
  if (ext == ".ply")
    check_ply(path, size);
  else
    check_off(path, size);
}

}  // namespace vks
