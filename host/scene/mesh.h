// Triangle meshes in model coordinates, as both backends' front end sees them.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace vks {

enum class Shading { flat, gouraud, phong };

struct Mesh {
  std::string name;
  std::vector<glm::vec3> positions;  // MC
  std::vector<glm::vec3> normals;    // MC unit vertex normals, or empty: face normals
  std::vector<glm::vec3> colors;     // displayed vertex colors (radiosity), or empty: lit
  // Vertex colors: each vertex's own diffuse color Od (linear), lit like the
  // material's and in its place (times its texture, if it has one), or empty.
  std::vector<glm::vec3> vertex_od;
  std::vector<glm::vec2> uvs;  // texture coordinates (s, t), t = 0 at an image's top, or empty
  // Triangles in scene order: a polygon with k vertices becomes the k - 2
  // triangles (v0, vi, vi+1) in place, so triangle ids follow the file.
  std::vector<glm::uvec3> triangles;
  // The polygon (face) each triangle came from, so that wireframes draw polygon
  // edges and not the diagonals of fanning; empty: every triangle is a face.
  std::vector<uint32_t> tri_faces;
  uint32_t face_count = 0;
  uint32_t material = 0;                // index into the scene's materials
  std::vector<uint32_t> tri_materials;  // per triangle (OBJ usemtl), or empty: `material`
  // Line primitives (glTF): vertex pairs, a point being a vertex paired with
  // itself, drawn one pixel wide in their material's Od.
  std::vector<glm::uvec2> lines;
  std::vector<uint32_t> line_materials;  // per line, or empty: `material`
  // Point primitives: vertices drawn as points (frame/points.h), in their
  // vertex color or else the material's Od, unlit.
  std::vector<uint32_t> points;
  glm::mat4 model{1.0f};           // MC -> WC
  bool cull = true;                // back-face culling for this object (off: two-sided)
  std::optional<Shading> shading;  // this object's shading mode, else the scene's
};

// Appends a polygon as k - 2 triangles, recording its face: a convex one as the
// textbook's fan (v0, vi, vi+1), a concave one by ear clipping in its plane.
void add_polygon(Mesh& mesh, const std::vector<unsigned>& polygon);

// Area-weighted vertex normals, split where adjacent faces meet at more than
// `crease_degrees`: vertices on a crease are duplicated, one per smooth side.
// Replaces positions/normals/triangles in place; triangle order is kept.
void compute_normals(Mesh& mesh, float crease_degrees);

}  // namespace vks
