"""vkscan: the classic rendering pipeline on Vulkan compute, headless.

    import vkscan
    r = vkscan.Renderer(640, 480)
    scene = vkscan.Scene.load("scenes/showcase.json")
    cam = vkscan.Camera.look_at(eye=(0, 1, 5), target=(0, 0, 0))
    out = r.render(scene, cam, aovs=("color", "depth", "object"))
    out["color"]   # uint8 (480, 640, 3), rows top to bottom

AOVs: color (uint8 sRGB, the PNG's pixels), linear (float32 RGB before the
tone map), depth (float32 reversed window depth, 1 at near, 0 where nothing
is drawn), z (float32 distance along the view axis, 0 where nothing is
drawn), ids (uint32 triangle ids), object (uint32, 1 + the object's index),
normal and albedo (float32 RGB), shadow (a list with one float32 array per
light: its shadow maps side by side as reversed depth, None for a light
that casts none). `Renderer(w, h, device="cpu")` renders with the CPU
reference instead of a Vulkan device. Bad arguments raise ValueError naming the
argument; a missing file FileNotFoundError; a bad file or a device failure
RuntimeError, with the message `vkscan render` prints.

`vkscan.encode_png(out["color"])` gives the PNG bytes `vkscan render -o`
writes for the same frame.
"""
import json as _json

from ._vkscan import Camera, Renderer, Scene, encode_png

__all__ = ["Camera", "Renderer", "Scene", "encode_png"]


def _json_text(value, name):
    if value is None:
        return ""
    if not isinstance(value, dict):
        raise ValueError(f"{name}: expected a dict with the scene format's keys")
    return _json.dumps(value)


def _add_mesh(self, vertices, faces=None, normals=None, uvs=None, material=None, transform=None, colors=None):
    """Adds an object from (N, 3) vertices and (M, 3) faces (None: a point
    cloud, every vertex a point), with optional (N, 3) linear vertex colors;
    returns its index."""
    return self._add_mesh(vertices, faces, normals, uvs, colors, _json_text(material, "material"), transform)


def _add_light(self, light):
    """One light as a dict with the scene format's keys: {"type": "point", "position": [...]}."""
    self._add_light(_json_text(light, "light"))


def _pose(self, animation, seconds):
    """Moves the objects, lights and camera as `animation` (its name or index
    in `animations`) has them at `seconds`, from the scene as first posed."""
    self._pose(self._animation(animation), seconds)


def _frame_range(self, animation, fps=None):
    """(first, end): the animation's frames first to end - 1 at `fps` (None: its own)."""
    return tuple(self._frame_range(self._animation(animation), fps or 0.0))


def _frame_time(self, animation, frame, fps=None):
    """The time in seconds frame `frame` of the animation shows at `fps` (None: its own)."""
    return self._frame_time(self._animation(animation), frame, fps or 0.0)


def _render(self, scene, camera, aovs=("color",), *, shading=None, cull=None, wireframe=None, tonemap=None,
            texture_filter=None, exposure=None, shadows=None, line_color=None, line_width=None,
            point_size=None, point_shape=None, previous_camera=None, previous_transforms=None):
    """A dict of NumPy arrays, one per AOV name, rows top to bottom.

    The keyword settings replace the scene file's render settings for this
    frame (None keeps the scene's), as `vkscan render`'s flags of the same
    names: shading "flat", "gouraud" or "phong"; cull "back" or "none";
    wireframe "off", "lines", "hidden" or "overlay"; tonemap "clamp" or
    "reinhard"; texture_filter "trilinear" or "anisotropic"; exposure in
    stops; shadows True or False; line_color (r, g, b); line_width in pixels;
    point_size in pixels and point_shape "square" or "disc" for point primitives.

    The "motion" AOV, float32 (H, W, 2), holds each pixel's displacement (x
    right, y down, in pixels) to where its surface point was in the frame
    before: seen through `previous_camera` (default: this camera), with each
    object's model matrix `previous_transforms[i]` (default: as now). The
    background gets 0.
    """
    if isinstance(aovs, str):
        aovs = (aovs,)
    settings = dict(shading=shading, cull=cull, wireframe=wireframe, tonemap=tonemap, texture_filter=texture_filter,
                    exposure=exposure, shadows=shadows, line_color=line_color, line_width=line_width,
                    point_size=point_size, point_shape=point_shape)
    return self._render(scene, camera, list(aovs), settings, previous_camera, previous_transforms)


Scene.add_mesh = _add_mesh
Scene.add_light = _add_light
Scene.pose = _pose
Scene.frame_range = _frame_range
Scene.frame_time = _frame_time
Renderer.render = _render
