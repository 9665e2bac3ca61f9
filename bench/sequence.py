#!/usr/bin/python3
"""A turntable's whole job three ways, side by side in one run: one
`vkscan render --turntable N` (one device, its kernels and buffers kept,
PNGs encoded while the next frame renders), N single-frame processes (a job
per frame, as a render farm or a shell loop runs them; the kernel cache warm,
their best case), and N x `vkscan bench`'s frame (compute + host stages + one
PNG encode on one thread). ROUNDS rounds alternate the three; medians are
quoted. The sequence's frames equal the processes' byte for byte.
Usage: bench/sequence.py [BUILD_DIR] [SCENE] [FRAMES] [ROUNDS]
"""
import filecmp
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    scene = sys.argv[2] if len(sys.argv) > 2 else "scenes/bench/bunny.json"
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 48
    rounds = int(sys.argv[4]) if len(sys.argv) > 4 else 3
    exe = os.path.join(build, "vkscan")
    sequence, processes, frame = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        def render(*args):
            subprocess.run([exe, "render", scene, "--turntable", str(n), *args], check=True)

        render("--frames", "0:1", "-o", os.path.join(tmp, "warm_{frame}.png"))  # the kernel cache
        for _ in range(rounds):
            t = time.perf_counter()
            render("-o", os.path.join(tmp, "s_{frame:03}.png"))
            sequence.append(time.perf_counter() - t)
            t = time.perf_counter()
            for k in range(n):
                render("--frames", f"{k}:{k + 1}", "-o", os.path.join(tmp, "p_{frame:03}.png"))
            processes.append(time.perf_counter() - t)
            bench = json.loads(subprocess.run([exe, "bench", scene, "--baseline", "none", "--frames", "20", "--json"],
                                              capture_output=True, text=True, check=True).stdout)
            frame.append((bench["compute_ms"]["median"] + bench["host_ms"]["median"] +
                          bench["png_ms"]["median"]) / 1000)
        for k in range(n):
            name = f"{k:03}.png"
            if not filecmp.cmp(os.path.join(tmp, "s_" + name), os.path.join(tmp, "p_" + name), shallow=False):
                sys.exit(f"frame {k}: the sequence's file differs from the single process's")
    seq, procs, one = statistics.median(sequence), statistics.median(processes), statistics.median(frame)
    print(f"{scene} {bench['width']}x{bench['height']}, {n} frames, {rounds} rounds, {bench['device']}:")
    print()
    print(f"| sequence s | {n} processes s | {n} x bench frame s (compute + host + PNG) | "
          f"sequence / frames | processes / sequence |")
    print("| --- | --- | --- | --- | --- |")
    print(f"| {seq:.2f} | {procs:.2f} | {n * one:.2f} ({bench['compute_ms']['median']:.1f} + "
          f"{bench['host_ms']['median']:.1f} + {bench['png_ms']['median']:.1f} ms) | {seq / (n * one):.2f} | "
          f"{procs / seq:.1f} |")


if __name__ == "__main__":
    main()
