#!/usr/bin/python3
"""Time to the first image: the wall time of whole `vkscan render` processes
against the minimal graphics program (vkscan_baseline_render: the same scene
loaded and framed by vkscan's code, drawn once by the benchmark baseline's
graphics pipeline, written to a PNG), side by side in one run, in three cache
states:

  warm         the driver's shader cache and vkscan's kernel cache both hold
               what the job needs (a repeated job; one unmeasured run first)
  driver off   MESA_SHADER_CACHE_DISABLE=true: the driver compiles every
               shader, vkscan's specialized kernels are still on disk
  fresh        the driver's cache off and an empty kernel cache for every run:
               a new machine (the baseline has no cache of its own, so its
               driver-off time is its fresh time)

Prints a Markdown table of medians over ROUNDS rounds (the programs alternate
within a round) and the ratios vkscan / baseline.
Usage: bench/startup.py [BUILD_DIR] [ROUNDS] [SCENE...]
"""
import glob
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

BUNNY = "/usr/share/glmark2/models/bunny.obj"


def scenes_to_time(args):
    if args:
        return [(s, None) for s in args]
    out = [(BUNNY, (960, 540))]
    out += [(s, None) for s in sorted(glob.glob("scenes/*.json"))]
    out += [(s, None) for s in sorted(glob.glob("scenes/bench/*.json"))]
    return out


def timed(cmd, env):
    start = time.perf_counter()
    r = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    secs = time.perf_counter() - start
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
    return secs


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    work = tempfile.mkdtemp(prefix="vkscan_startup_")
    base_env = dict(os.environ)
    base_env.setdefault("XDG_RUNTIME_DIR", work)
    base_env["VKSCAN_CACHE_DIR"] = os.path.join(work, "kernel-cache")
    off_env = dict(base_env, MESA_SHADER_CACHE_DISABLE="true")
    out_png = os.path.join(work, "out.png")
    vkscan, baseline = os.path.join(build, "vkscan"), os.path.join(build, "vkscan_baseline_render")

    rows = []
    for scene, size in scenes_to_time(sys.argv[3:]):
        # One image: an animated scene's rest pose, as the baseline draws it.
        v_cmd = [vkscan, "render", scene, "--animation", "none", "-o", out_png]
        b_cmd = [baseline, scene, out_png]
        if size:
            v_cmd += ["--width", str(size[0]), "--height", str(size[1])]
            b_cmd += [str(size[0]), str(size[1])]
        timed(v_cmd, base_env), timed(b_cmd, base_env)  # fill both caches
        t = {k: [] for k in ("vw", "bw", "vo", "bo", "vf")}
        for r in range(rounds):
            fresh_env = dict(off_env, VKSCAN_CACHE_DIR=os.path.join(work, f"fresh-{len(rows)}-{r}"))
            t["vw"].append(timed(v_cmd, base_env))
            t["bw"].append(timed(b_cmd, base_env))
            t["vo"].append(timed(v_cmd, off_env))
            t["bo"].append(timed(b_cmd, off_env))
            t["vf"].append(timed(v_cmd, fresh_env))
        m = {k: statistics.median(v) for k, v in t.items()}
        name = os.path.basename(scene) + (f" {size[0]}x{size[1]}" if size else "")
        rows.append((name, m))
        print(f"{name}: " + ", ".join(f"{k} {v:.2f}" for k, v in m.items()), file=sys.stderr)

    lines = subprocess.run([vkscan, "devices"], env=base_env, capture_output=True, text=True).stdout.splitlines()
    at = next((i for i, line in enumerate(lines) if line.startswith("*")), None)
    chosen = "the default Vulkan device"
    if at is not None:
        chosen = "device: " + lines[at].split(":", 1)[1].strip()
        if at + 1 < len(lines) and lines[at + 1].strip().startswith("driver "):
            chosen += "; driver: " + lines[at + 1].strip()[len("driver "):].split(",")[0]
    print(f"Machine: {os.cpu_count()} cores, {cpu_name()}; {chosen}; "
          f"{time.strftime('%Y-%m-%d', time.gmtime())}; medians of {rounds} rounds, seconds per process")
    print()
    print("| scene | baseline warm | vkscan warm | ratio | baseline driver off | vkscan driver off | ratio "
          "| vkscan fresh | ratio |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for name, m in rows:
        print(f"| {name} | {m['bw']:.2f} | {m['vw']:.2f} | {m['vw'] / m['bw']:.1f} | {m['bo']:.2f} | {m['vo']:.2f} "
              f"| {m['vo'] / m['bo']:.1f} | {m['vf']:.2f} | {m['vf'] / m['bo']:.1f} |")
    subprocess.run(["rm", "-rf", work])


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


if __name__ == "__main__":
    main()
