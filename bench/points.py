#!/usr/bin/python3
"""A million-point cloud (a colored sphere shell written as a binary PLY,
the usual scan format) through `vkscan bench` at 1920 x 1080: the compute
path's points against the graphics pipeline drawing the same points as a
POINT_LIST (lavapipe's, on the CPU), at point sizes 1 and 3, side by side in
one process each; medians over FRAMES frames.
Usage: bench/points.py [BUILD_DIR] [POINTS] [FRAMES]
"""
import json
import math
import os
import random
import struct
import subprocess
import sys
import tempfile


def write_cloud(path, n):
    """n points on the unit sphere (a golden-angle spiral), colored by position."""
    random.seed(1)
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                 "property float x\nproperty float y\nproperty float z\n"
                 "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n" % n).encode())
        golden = math.pi * (3 - math.sqrt(5))
        rows = bytearray()
        for i in range(n):
            y = 1 - 2 * (i + 0.5) / n
            r = math.sqrt(1 - y * y)
            x, z = r * math.cos(golden * i), r * math.sin(golden * i)
            rows += struct.pack("<3f3B", x, y, z, int(127.5 * (x + 1)), int(127.5 * (y + 1)), int(127.5 * (z + 1)))
        f.write(rows)


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 1000000
    frames = sys.argv[3] if len(sys.argv) > 3 else "20"
    exe = os.path.join(build, "vkscan")
    with tempfile.TemporaryDirectory() as tmp:
        cloud = os.path.join(tmp, "cloud.ply")
        write_cloud(cloud, n)
        print(f"| points | size | vkscan compute ms | host ms | graphics POINT_LIST ms | ratio | end to end | image match |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- |")
        for size in (1, 3):
            out = subprocess.run([exe, "bench", cloud, "--width", "1920", "--height", "1080", "--point-size",
                                  str(size), "--baseline", "graphics", "--frames", frames, "--json"],
                                 capture_output=True, text=True, check=True).stdout
            b = json.loads(out)
            print(f"| {b['points']} | {size} | {b['compute_ms']['median']:.2f} | {b['host_ms']['median']:.2f} | "
                  f"{b['baseline_ms']['median']:.2f} | {b['ratio']:.2f} | {b['end_to_end_ratio']:.2f} | "
                  f"{100 * b['image_match']:.2f}% |")
        print(f"\n{b['device']} ({b['driver']})")


if __name__ == "__main__":
    main()
