#!/usr/bin/python3
"""A turntable of a model: N views around it, with depth and instance masks,
into one NumPy file (color (N, H, W, 3) uint8, depth and z (N, H, W) float32,
object (N, H, W) uint32, and the cameras' 4x4 OpenCV poses and intrinsics).

    PYTHONPATH=build/python python3 examples/turntable.py MODEL.gltf turntable.npz [--views 36] [--size 320x240]
"""
import argparse
import math

import numpy as np

import vkscan


def orbit_pose(center, radius, angle, height):
    """The OpenCV camera-to-world pose (x right, y down, z forward) of a camera on a circle, looking at center."""
    eye = center + np.array([radius * math.sin(angle), height, radius * math.cos(angle)])
    forward = (center - eye) / np.linalg.norm(center - eye)
    right = np.cross(forward, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = right, down, forward, eye
    return pose


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("model", help="any file vkscan reads (.gltf, .glb, .obj, .json, ...)")
    p.add_argument("out", help="the .npz to write")
    p.add_argument("--views", type=int, default=36)
    p.add_argument("--size", default="320x240", help="WIDTHxHEIGHT")
    a = p.parse_args()
    width, height = map(int, a.size.split("x"))
    scene = vkscan.Scene.load(a.model)
    lo, hi = map(np.asarray, scene.bounds)
    center, radius = (lo + hi) / 2, np.linalg.norm(hi - lo) / 2
    f = height / (2 * math.tan(math.radians(40) / 2))  # a 40 degree vertical field of view
    cx, cy = (width - 1) / 2, (height - 1) / 2
    renderer = vkscan.Renderer(width, height)
    frames = {k: [] for k in ("color", "depth", "z", "object")}
    poses = []
    for k in range(a.views):
        pose = orbit_pose(center, 2.6 * radius, 2 * math.pi * k / a.views, 0.6 * radius)
        camera = vkscan.Camera.from_intrinsics(f, f, cx, cy, pose, 0.2 * radius, 6 * radius)
        out = renderer.render(scene, camera, aovs=tuple(frames))
        for name in frames:
            frames[name].append(out[name])
        poses.append(pose)
    K = np.array([[f, 0, cx], [0, f, cy], [0, 0, 1]])
    np.savez_compressed(a.out, **{k: np.stack(v) for k, v in frames.items()}, poses=np.stack(poses), K=K)
    print(f"{a.out}: {a.views} views of {width}x{height}, {scene.object_count} objects, "
          f"{renderer.pipelines_created} pipelines created")


if __name__ == "__main__":
    main()
