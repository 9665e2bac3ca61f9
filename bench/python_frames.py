#!/usr/bin/python3
"""The Python module's cost per frame against `vkscan bench`'s frame: K frames
of one scene through one vkscan.Renderer (the whole frame: host stages,
upload, kernels, read-back, the NumPy arrays), against bench's compute +
host stages of the same scene in the same run. The two alternate over
ROUNDS rounds (the machine's speed drifts by 10-20% within a minute), and
the medians of all frames of each are compared.
Usage: PYTHONPATH=BUILD/python bench/python_frames.py [BUILD_DIR] [SCENE] [FRAMES] [AOVS...]
"""
import json
import os
import statistics
import subprocess
import sys
import time

import vkscan


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    scene_path = sys.argv[2] if len(sys.argv) > 2 else "scenes/bench/bunny.json"
    frames = int(sys.argv[3]) if len(sys.argv) > 3 else 20
    aovs = tuple(sys.argv[4:]) or ("color",)
    rounds = 3
    renderer = scene = camera = None
    times, bench_times = [], []
    for _ in range(rounds):
        bench = json.loads(subprocess.run([os.path.join(build, "vkscan"), "bench", scene_path, "--frames",
                                           str(frames), "--baseline", "none", "--json"], capture_output=True,
                                          text=True, check=True).stdout)
        bench_times.append(bench["compute_ms"]["median"] + bench["host_ms"]["median"])
        width, height = bench["width"], bench["height"]
        if renderer is None:
            renderer = vkscan.Renderer(width, height)
            scene = vkscan.Scene.load(scene_path)
            camera = vkscan.Camera.default()  # the frame vkscan bench times
        for _ in range(2):
            renderer.render(scene, camera, aovs)
        for _ in range(frames):
            t = time.perf_counter()
            renderer.render(scene, camera, aovs)
            times.append((time.perf_counter() - t) * 1000)
    ours = statistics.median(times)
    theirs = statistics.median(bench_times)
    print(f"{scene_path} {width}x{height}, aovs {', '.join(aovs)}: Renderer.render median {ours:.1f} ms "
          f"(min {min(times):.1f}); vkscan bench compute + host {theirs:.1f} ms; ratio {ours / theirs:.2f}")


if __name__ == "__main__":
    main()
