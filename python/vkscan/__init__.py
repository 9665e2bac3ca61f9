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
normal and albedo (float32 RGB). Bad arguments raise ValueError naming the
argument; a missing file FileNotFoundError; a bad file or a device failure
RuntimeError, with the message `vkscan render` prints.
"""
import json as _json

from ._vkscan import Camera, Renderer, Scene

__all__ = ["Camera", "Renderer", "Scene"]


def _json_text(value, name):
    if value is None:
        return ""
    if not isinstance(value, dict):
        raise ValueError(f"{name}: expected a dict with the scene format's keys")
    return _json.dumps(value)


def _add_mesh(self, vertices, faces, normals=None, uvs=None, material=None, transform=None):
    """Adds an object from (N, 3) vertices and (M, 3) faces; returns its index."""
    return self._add_mesh(vertices, faces, normals, uvs, _json_text(material, "material"), transform)


def _add_light(self, light):
    """One light as a dict with the scene format's keys: {"type": "point", "position": [...]}."""
    self._add_light(_json_text(light, "light"))


def _render(self, scene, camera, aovs=("color",)):
    """A dict of NumPy arrays, one per AOV name, rows top to bottom."""
    if isinstance(aovs, str):
        aovs = (aovs,)
    return self._render(scene, camera, list(aovs))


Scene.add_mesh = _add_mesh
Scene.add_light = _add_light
Renderer.render = _render
