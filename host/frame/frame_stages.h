// The stages of build_frame and build_depth_frame (frame.h), in the order they
// run: classify the objects' boxes, then per object the vertex pass and the
// triangle pass, then clip the triangles that cross the view volume. Each
// pass is spread over the CPU's cores (util/parallel.h). A depth frame runs the
// same stages without the shading records (FrameBuilder::records false).
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "frame/frame.h"
#include "frame/setup.h"

namespace vks {

// Where an object's box lies against the view volume (textbook ch. 19: fully
// outside -> skipped, fully inside -> no clipping for any of its triangles).
enum class BoxClass { outside, inside, partial };
BoxClass classify_box(const Bounds& box, const glm::dmat4& clip_from_world);

// The view a frame is built for: its projection, and the eye of the
// textbook's NPC back-face test pulled back to WC (backface_e).
struct FrameView {
  glm::dmat4 clip_from_world{1.0};
  glm::dvec4 eye_npc{0.0};
  int width = 0, height = 0;
};
FrameView make_view(const glm::dmat4& clip_from_world, int width, int height);

// What the vertex pass keeps of one mesh past itself.
struct MeshVertices {
  std::span<glm::dvec4> clip;       // clip-space positions
  std::span<DeviceCorner> device;   // the same in device coordinates, where converted ahead
  std::vector<glm::dvec3> world;    // WC positions, where read (the plane back-face test, edges)
  std::vector<glm::dvec3> normals;  // WC normals, where read (edges)
  std::vector<uint8_t> facing;      // per vertex with a normal: it faces the eye
};

// A triangle that crossed a clip plane: its vertices in the frame's clip-space
// array and its id.
struct ClipCandidate {
  uint v[3];
  uint id;
};

// What one block of a mesh's triangles passes on, in triangle order (a cache
// line of its own: the blocks are written side by side).
struct alignas(64) TriangleBlock {
  std::vector<RasterTri> tris;  // set up, not clipped
  std::vector<ClipCandidate> to_clip;
  uint64_t backface = 0, outside = 0;
};

// What the passes take from the frame's settings.
struct PassOptions {
  Cull cull = Cull::back;
  Wireframe wireframe = Wireframe::off;
  Shading shading = Shading::phong;  // for objects without their own mode
  bool force_shading = false;        // every object in `shading`
};

// What the passes decide once per mesh.
struct MeshPass {
  size_t shade_base;  // the mesh's first shading record
  Shading shading;    // its mode, after the frame's
  bool given;         // corner colors given (radiosity): displayed as given, unlit
  bool cull;          // back faces culled
};

// Builds one frame's records mesh by mesh. `records` false: a depth frame
// (raster records and jobs only, for shadow maps and hemicubes).
class FrameBuilder {
 public:
  FrameBuilder(const std::vector<Mesh>& meshes, const FrameView& view, bool records, Frame& frame);
  void classify_objects();                              // the boxes, and the records' room
  void add_mesh(size_t m, const PassOptions& options);  // vertex and triangle passes
  void clip_crossing();                                 // the pieces of triangles that cross a clip plane
  double transform_ms() const { return transform_ms_; }
  double cull_ms() const { return cull_ms_; }
  double clip_ms() const { return clip_ms_; }

 private:
  void transform_vertices(const Mesh& mesh, const PassOptions& options, bool inside, MeshVertices& out);
  void add_mesh_shading(const Mesh& mesh, const MeshPass& pass);
  size_t triangle_pass(size_t m, const MeshVertices& v, const PassOptions& options, const MeshPass& pass);
  void join_blocks(size_t used);

  const std::vector<Mesh>& meshes_;
  const FrameView view_;
  const bool records_;
  Frame& f_;
  std::vector<BoxClass> where_;
  std::unique_ptr<glm::dvec4[]> clip_;      // every visible object's clip-space vertices, one after another
  std::unique_ptr<DeviceCorner[]> device_;  // and their device coordinates, where converted ahead
  size_t clip_used_ = 0, tris_used_ = 0;
  bool materials_mixed_ = false;  // the shaded triangles have more than one material
  uint id_ = 1, first_face_ = 1, vertex_offset_ = 0, point_id_ = 1;
  std::vector<TriangleBlock> blocks_;
  std::vector<ClipCandidate> to_clip_;
  double transform_ms_ = 0, cull_ms_ = 0, clip_ms_ = 0;
};

}  // namespace vks
