// Reading JSON with paths in every message: the object reader the scene
// format's parts share (host/scene/scene_json.cpp, host/scene/scene_objects.cpp).
#pragma once
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/names.h"
#include "scene/scene.h"
#include "scene/scene_keys.h"

namespace vks {

using json = nlohmann::json;

// A JSON object being read: which keys were read, so that the rest can be
// reported as unknown, and where it is, for messages. `section` names its
// keys in scene_keys.h (null: keys are names, as the materials').
struct Obj {
  const json& j;
  std::string path;
  const std::string& file;
  const SceneSection* section;
  std::set<std::string> read;

  Obj(const json& value, std::string where, const std::string& f, const char* section_name)
      : j(value), path(std::move(where)), file(f), section(section_name ? &scene_section(section_name) : nullptr) {
    if (!j.is_object()) fail(path, "expected an object");
  }
  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    throw std::runtime_error(file + ": " + (where.empty() ? "/" : where) + ": " + why);
  }
  bool has(const std::string& key) {
    declared(key);
    read.insert(key);
    return j.contains(key);
  }
  const json& at(const std::string& key) {
    declared(key);
    read.insert(key);
    if (!j.contains(key)) fail(path, "missing key '" + key + "'");
    return j.at(key);
  }
  std::string sub(const std::string& key) const { return path + "/" + key; }
  // The reader reads only the keys its section declares (and documents).
  void declared(const std::string& key) const {
    if (!section) return;
    for (std::string_view k : section->keys)
      if (k == key) return;
    throw std::logic_error("the scene reader reads '" + key + "' of " + std::string(section->name) +
                           ", which scene_keys.cpp does not declare");
  }
  void done() const {
    for (auto& [key, value] : j.items())
      if (!read.count(key)) fail(sub(key), "unknown key (docs/scene-format.md lists them)");
  }

  double number(const std::string& key) {
    const json& v = at(key);
    if (!v.is_number()) fail(sub(key), "expected a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) fail(sub(key), "expected a finite number");
    return d;
  }
  // A number in [lo, hi] (or (lo, hi] when lo_open), or `fallback` when absent.
  float number(const std::string& key, double fallback, double lo, double hi, bool lo_open = false) {
    if (!has(key)) return float(fallback);
    double d = number(key);
    if (d < lo || d > hi || (lo_open && d == lo)) {
      std::ostringstream range;
      range << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
      fail(sub(key), std::to_string(d) + " is outside " + range.str());
    }
    return float(d);
  }
  int integer(const json& v, const std::string& where, int lo) const {
    if (!v.is_number_integer()) fail(where, "expected an integer");
    long long n = v.get<long long>();
    if (n < lo || n > 1 << 24) fail(where, std::to_string(n) + " must be at least " + std::to_string(lo));
    return int(n);
  }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    if (!at(key).is_boolean()) fail(sub(key), "expected true or false");
    return at(key).get<bool>();
  }
  std::string string(const std::string& key) {
    if (!at(key).is_string()) fail(sub(key), "expected a string");
    return at(key).get<std::string>();
  }
  // One of the table's names, as its value.
  template <class T, size_t N>
  T choice(const std::string& key, const Named<T> (&table)[N]) {
    const std::string s = string(key);
    if (std::optional<T> v = find_name(table, s)) return *v;
    std::string list;
    for (const Named<T>& n : table) list += std::string(list.empty() ? "" : ", ") + n.name;
    fail(sub(key), "'" + s + "' is not one of " + list);
  }
  std::vector<double> numbers(const json& v, const std::string& where, size_t n) const {
    if (!v.is_array() || v.size() != n) fail(where, "expected an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (size_t i = 0; i < n; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
        fail(where + "/" + std::to_string(i), "expected a finite number");
      out.push_back(v[i].get<double>());
    }
    return out;
  }
  glm::vec3 vec3(const json& v, const std::string& where) const {
    auto d = numbers(v, where, 3);
    return glm::vec3(d[0], d[1], d[2]);
  }
  glm::vec3 vec3(const std::string& key) { return vec3(at(key), sub(key)); }
  glm::vec3 direction(const std::string& key) {
    glm::vec3 d = vec3(key);
    if (glm::length(d) == 0.0f) fail(sub(key), "a direction must not have zero length");
    return glm::normalize(d);
  }
  glm::vec2 vec2(const std::string& key) {
    auto d = numbers(at(key), sub(key), 2);
    return glm::vec2(d[0], d[1]);
  }
  // A linear RGB color: a single number means grey; no negative channels.
  glm::vec3 color(const std::string& key, glm::vec3 fallback) {
    if (!has(key)) return fallback;
    glm::vec3 c = at(key).is_number() ? glm::vec3(float(number(key))) : vec3(key);
    if (c.x < 0 || c.y < 0 || c.z < 0) fail(sub(key), "color channels must not be negative");
    return c;
  }
};

// An entry of "objects": a mesh, prototype, polygons or radiosity_mesh, with
// its material, deformations and transform.
Mesh read_object(Obj o, Scene& s, const std::filesystem::path& folder);

// The scene's "animation", read after its objects and lights (which its tracks name).
Animation read_animation(Obj o, const Scene& s);

}  // namespace vks
