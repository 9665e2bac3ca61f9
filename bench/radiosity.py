#!/usr/bin/python3
"""The Cornell box's radiosity by shooting to 1% unshot power, at hemicube
N = 128 and 256, with both form factors (closed-form, the default, and the
hemicube's own): shots per second and the time to 1% unshot from a plain run,
then the time per shot in each stage from a run with --stage-times (whose GPU
timestamps slow lavapipe down, so its total is not the plain run's).
Prints a Markdown table. Usage: bench/radiosity.py [BUILD_DIR]
"""
import os
import re
import subprocess
import sys
import tempfile

STAGES = re.compile(r"per row: hemicube setup ([\d.]+) ms, GPU call ([\d.]+) ms \(raster ([\d.]+), sum ([\d.]+)\), "
                    r"closed form ([\d.]+) ms, select ([\d.]+) ms, update ([\d.]+) ms")
SOLVE = re.compile(r"shooting: (\d+) patches, (\d+) shots, unshot [\d.]+% of the emitted power, in ([\d.]+) s "
                   r"\((\d+) shots/s\)")


def solve(exe, out, form_factors, n, extra=()):
    cmd = [exe, "radiosity", "scenes/cornell.json", "-o", out, "--hemicube", str(n), "--form-factors", form_factors]
    log = subprocess.run(cmd + list(extra), capture_output=True, text=True, check=True).stderr
    return log


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    exe = os.path.join(build, "vkscan")
    out = os.path.join(tempfile.mkdtemp(), "cornell.png")
    print("| N | form factors | patches | shots to 1% | time to 1% | shots/s | hemicube setup | GPU raster | GPU sum "
          "| other GPU call | closed form | select | update |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for n in (128, 256):
        for form_factors in ("closed-form", "hemicube"):
            patches, shots, secs, rate = SOLVE.search(solve(exe, out, form_factors, n)).groups()
            setup, call, raster, summed, closed, select, update = map(
                float, STAGES.search(solve(exe, out, form_factors, n, ["--stage-times"])).groups())
            other = call - raster - summed  # uploads, submit and wait, read back
            print(f"| {n} | {form_factors} | {patches} | {shots} | {float(secs):.1f} s | {rate} | {setup:.2f} | "
                  f"{raster:.2f} | {summed:.2f} | {other:.2f} | {closed:.2f} | {select:.3f} | {update:.3f} |")
    devices = subprocess.run([exe, "devices"], capture_output=True, text=True, check=True).stdout
    picked = next(line for line in devices.splitlines() if line.startswith("* "))
    print()
    print(picked[2:].split(": ", 1)[1])


if __name__ == "__main__":
    main()
