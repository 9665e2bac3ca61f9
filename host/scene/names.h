// The names of the choices that scene files and the command line share, one
// table each: the scene reader (json_reader.h: Obj::choice) and the flags
// (app/cli.cpp) both read these, so a name is spelled in one place.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "frame/camera.h"
#include "frame/frame.h"
#include "scene/mesh.h"
#include "scene/prototypes.h"

namespace vks {

template <class T>
struct Named {
  const char* name;
  T value;
};

inline constexpr Named<Shading> kShadingNames[] = {
    {"flat", Shading::flat}, {"gouraud", Shading::gouraud}, {"phong", Shading::phong}};
inline constexpr Named<Cull> kCullNames[] = {{"back", Cull::back}, {"none", Cull::none}};
inline constexpr Named<Wireframe> kWireframeNames[] = {{"off", Wireframe::off},
                                                       {"lines", Wireframe::lines},
                                                       {"hidden", Wireframe::hidden},
                                                       {"overlay", Wireframe::overlay}};
inline constexpr Named<Projection> kProjectionNames[] = {{"perspective", Projection::perspective},
                                                         {"parallel", Projection::parallel}};
inline constexpr Named<uint> kPointShapeNames[] = {{"square", POINT_SQUARE}, {"disc", POINT_DISC}};
inline constexpr Named<uint> kTonemapNames[] = {{"clamp", TONEMAP_CLAMP}, {"reinhard", TONEMAP_REINHARD}};
// Texture filtering as the most trilinear probes per lookup.
inline constexpr Named<int> kTextureFilterNames[] = {{"trilinear", 1}, {"anisotropic", 8}};
inline constexpr Named<uint> kAddressNames[] = {{"repeat", TEX_ADDRESS_REPEAT}, {"clamp", TEX_ADDRESS_CLAMP}};
inline constexpr Named<uint> kProceduralNames[] = {
    {"checker", PROC_CHECKER}, {"wood", PROC_WOOD}, {"marble", PROC_MARBLE}};
inline constexpr Named<uint> kLightNames[] = {
    {"ambient", LIGHT_AMBIENT}, {"directional", LIGHT_DIRECTIONAL}, {"point", LIGHT_POINT}, {"spot", LIGHT_SPOT}};
inline constexpr Named<PrototypeKind> kPrototypeNames[] = {
    {"cube", PrototypeKind::cube}, {"sphere", PrototypeKind::sphere}, {"cylinder", PrototypeKind::cylinder},
    {"cone", PrototypeKind::cone}, {"torus", PrototypeKind::torus},   {"plane", PrototypeKind::plane}};
inline constexpr Named<const char*> kSolverNames[] = {{"shooting", "shooting"}, {"gauss-seidel", "gauss-seidel"}};
inline constexpr Named<const char*> kFormFactorNames[] = {{"closed-form", "closed-form"}, {"hemicube", "hemicube"}};
inline constexpr Named<bool> kSwitchNames[] = {{"on", true}, {"off", false}};

template <class T, size_t N>
std::vector<std::string> names_of(const Named<T> (&table)[N]) {
  std::vector<std::string> names;
  for (const Named<T>& n : table) names.push_back(n.name);
  return names;
}

// "a, b or c", for help texts.
template <class T, size_t N>
std::string name_list(const Named<T> (&table)[N]) {
  std::string s;
  for (size_t i = 0; i < N; ++i) s += std::string(i == 0 ? "" : i + 1 == N ? " or " : ", ") + table[i].name;
  return s;
}

template <class T, size_t N>
std::optional<T> find_name(const Named<T> (&table)[N], std::string_view name) {
  for (const Named<T>& n : table)
    if (name == n.name) return n.value;
  return std::nullopt;
}

// The name of `value` in `table` (each value has one).
template <class T, size_t N>
const char* name_of(const Named<T> (&table)[N], T value) {
  for (const Named<T>& n : table)
    if (n.value == value) return n.name;
  return table[0].name;
}

}  // namespace vks
