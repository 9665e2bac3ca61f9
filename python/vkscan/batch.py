"""Render a dataset: a list of jobs, in this process or across a Dask cluster.

    python3 -m vkscan.batch JOBS.json --out DIR [--workers N | --scheduler ADDRESS]

JOBS.json is a list of jobs (or {"jobs": [...]}), each
    {"name": "view_000", "scene": "scenes/showcase.json",
     "camera": {"eye": [0, 1, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 45, "near": 0.5, "far": 50}
            or {"fx": 500, "fy": 500, "cx": 319.5, "cy": 239.5, "pose": [[...4 rows...]],
                "near": 0.1, "far": 100, "convention": "opencv"},
     "width": 640, "height": 480, "aovs": ["color", "depth", "object"]}
("scene" relative to the job file's folder, or absolute) and gives DIR/NAME.png (the color) and DIR/NAME.npz (every AOV asked for, as
arrays). A job whose two files exist is skipped, so a rerun resumes; each file
is written whole under a temporary name and renamed. A job that fails is
reported by name and the others go on; the exit code is 1 if any failed, 2 for
a bad job file.

Without --workers or --scheduler the jobs run in this process. --workers N
starts a local cluster of N worker processes; --scheduler ADDRESS joins a
running one (`dask-scheduler`, then `dask-worker ADDRESS` on each machine;
every worker must read the scene files at the paths the jobs give). Each worker
process keeps one Renderer per image size and its loaded scenes, and returns
the files' bytes, which this process writes: the same jobs give the same files
bit for bit however they are spread.
"""
import argparse
import io
import json
import os
import re
import struct
import sys
import time

import numpy as np

import vkscan

AOVS = ("color", "linear", "depth", "z", "ids", "object", "normal", "albedo")
JOB_KEYS = {"name", "scene", "camera", "width", "height", "aovs"}
LOOK_AT_KEYS = {"eye", "target", "up", "fovy", "near", "far"}
INTRINSIC_KEYS = {"fx", "fy", "cx", "cy", "pose", "near", "far", "convention"}


class JobFileError(ValueError):
    pass


def read_jobs(path):
    """The jobs of a file, each checked; raises JobFileError naming the file and the JSON path."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except OSError as e:
        raise JobFileError(f"{path}: {e.strerror}")
    except json.JSONDecodeError as e:
        raise JobFileError(f"{path}:{e.lineno}: {e.msg}")
    jobs = doc.get("jobs") if isinstance(doc, dict) else doc
    if not isinstance(jobs, list) or not jobs:
        raise JobFileError(f"{path}: expected a list of jobs (or {{\"jobs\": [...]}})")
    names = set()
    folder = os.path.dirname(os.path.abspath(path))
    for i, job in enumerate(jobs):
        where = f"{path}: /{'jobs/' if isinstance(doc, dict) else ''}{i}"
        check_job(job, where)
        # Relative to the job file, and absolute for the workers, wherever they run.
        job["scene"] = os.path.normpath(os.path.join(folder, job["scene"]))
        if job["name"] in names:
            raise JobFileError(f"{where}/name: '{job['name']}' is the name of an earlier job")
        names.add(job["name"])
    return jobs


def check_job(job, where):
    if not isinstance(job, dict):
        raise JobFileError(f"{where}: expected an object")
    for key in job:
        if key not in JOB_KEYS:
            raise JobFileError(f"{where}/{key}: unknown key (expected {', '.join(sorted(JOB_KEYS))})")
    for key in ("name", "scene", "camera"):
        if key not in job:
            raise JobFileError(f"{where}: missing '{key}'")
    if not isinstance(job["name"], str) or not re.fullmatch(r"[A-Za-z0-9_.-]+", job["name"]) or \
            job["name"].startswith("."):
        raise JobFileError(f"{where}/name: expected a file name of letters, digits, '_', '-' and '.'")
    if not isinstance(job["scene"], str):
        raise JobFileError(f"{where}/scene: expected a path")
    for key in ("width", "height"):
        value = job.get(key, 640 if key == "width" else 480)
        if not isinstance(value, int) or isinstance(value, bool) or not 1 <= value <= 16384:
            raise JobFileError(f"{where}/{key}: expected an integer from 1 to 16384")
    aovs = job.get("aovs", ["color"])
    if not isinstance(aovs, list) or not all(a in AOVS for a in aovs):
        raise JobFileError(f"{where}/aovs: expected a list of {', '.join(AOVS)}")
    cam = job["camera"]
    if not isinstance(cam, dict):
        raise JobFileError(f"{where}/camera: expected an object")
    allowed = INTRINSIC_KEYS if "fx" in cam else LOOK_AT_KEYS
    for key in cam:
        if key not in allowed:
            raise JobFileError(f"{where}/camera/{key}: unknown key for a "
                               f"{'intrinsic' if 'fx' in cam else 'look-at'} camera")
    needed = ("fx", "fy", "cx", "cy", "pose", "near", "far") if "fx" in cam else ("eye", "target")
    for key in needed:
        if key not in cam:
            raise JobFileError(f"{where}/camera: missing '{key}'")


def camera_of(cam):
    if "fx" in cam:
        return vkscan.Camera.from_intrinsics(cam["fx"], cam["fy"], cam["cx"], cam["cy"], np.asarray(cam["pose"], float),
                                             cam["near"], cam["far"], cam.get("convention", "opencv"))
    return vkscan.Camera.look_at(cam["eye"], cam["target"], cam.get("up", (0, 1, 0)), cam.get("fovy", 45),
                                 cam.get("near"), cam.get("far"))


def png_bytes(rgb):
    """The PNG `vkscan render` writes for these pixels (vkscan.encode_png): the same bytes for the same pixels."""
    return vkscan.encode_png(rgb)


def npz_bytes(arrays):
    """np.load reads it: one .npy entry per array in name order, deflated by libdeflate at level 6, with a fixed
    date, so the bytes depend on the arrays alone. Written here rather than by zipfile, whose zlib took longer than
    the frame (a 1080p depth array 43 ms)."""
    entries, directory = [], []
    offset = 0
    for name in sorted(arrays):
        body = io.BytesIO()
        np.lib.format.write_array(body, np.ascontiguousarray(arrays[name]), allow_pickle=False)
        data = body.getbuffer()
        crc, packed = vkscan._vkscan._deflate_raw(data)
        if len(data) > 0xFFFFFFFF or offset > 0xFFFFFFFF:
            raise ValueError(f"{name}: larger than a zip without its 64-bit extension holds")
        file_name = (name + ".npy").encode()
        # version 2.0, no flags, deflate, 00:00 on 1980-01-01 (DOS date 0x21), CRC-32, sizes
        fields = struct.pack("<HHHHHIII", 20, 0, 8, 0, 0x21, crc, len(packed), len(data))
        local = struct.pack("<I", 0x04034B50) + fields + struct.pack("<HH", len(file_name), 0) + file_name
        directory.append(struct.pack("<IH", 0x02014B50, 20) + fields +
                         struct.pack("<HHHHHII", len(file_name), 0, 0, 0, 0, 0, offset) + file_name)
        entries += [local, packed]
        offset += len(local) + len(packed)
    central = b"".join(directory)
    end = struct.pack("<IHHHHIIH", 0x06054B50, 0, 0, len(directory), len(directory), len(central), offset, 0)
    return b"".join(entries) + central + end


# One worker process's renderers (by image size) and loaded scenes.
_renderers = {}
_scenes = {}


def render_job(job):
    """(name, png bytes, npz bytes, None) or (name, None, None, message)."""
    try:
        size = (job.get("width", 640), job.get("height", 480))
        if size not in _renderers:
            _renderers[size] = vkscan.Renderer(*size)
        if job["scene"] not in _scenes:
            _scenes[job["scene"]] = vkscan.Scene.load(job["scene"])
        aovs = list(dict.fromkeys(["color"] + list(job.get("aovs", ["color"]))))
        out = _renderers[size].render(_scenes[job["scene"]], camera_of(job["camera"]), aovs)
        wanted = {k: v for k, v in out.items() if k in job.get("aovs", ["color"])}
        return job["name"], png_bytes(out["color"]), npz_bytes(wanted), None
    except (ValueError, RuntimeError, OSError) as e:
        return job["name"], None, None, str(e)


def outputs(out_dir, name):
    return os.path.join(out_dir, name + ".png"), os.path.join(out_dir, name + ".npz")


def write_atomically(path, data):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def run(jobs, out_dir, workers=None, scheduler=None, log=sys.stderr):
    """Renders the jobs not done yet; returns (done, skipped, failed names)."""
    os.makedirs(out_dir, exist_ok=True)
    todo = [j for j in jobs if not all(os.path.exists(p) for p in outputs(out_dir, j["name"]))]
    skipped = len(jobs) - len(todo)
    if skipped:
        print(f"vkscan.batch: {skipped} of {len(jobs)} jobs already done", file=log)
    failed, done, start = [], 0, time.monotonic()

    def finish(result):
        nonlocal done
        name, png, npz, error = result
        if error is not None:
            failed.append(name)
            print(f"vkscan.batch: {name}: {error}", file=log)
            return
        png_path, npz_path = outputs(out_dir, name)
        write_atomically(npz_path, npz)
        write_atomically(png_path, png)
        done += 1
        print(f"vkscan.batch: [{done + len(failed)}/{len(todo)}] {name} ({time.monotonic() - start:.1f} s)", file=log)

    if workers is None and scheduler is None:
        for job in todo:
            finish(render_job(job))
    else:
        from distributed import Client, LocalCluster, as_completed
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None) if scheduler is None else None
        with Client(cluster if cluster is not None else scheduler) as client:
            futures = client.map(render_job, todo, pure=False)
            for future in as_completed(futures):
                finish(future.result())
        if cluster is not None:
            cluster.close()
    return done, skipped, failed


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m vkscan.batch", description=__doc__.split("\n\n")[0])
    p.add_argument("jobs", help="the job file (JSON)")
    p.add_argument("--out", required=True, help="the folder for NAME.png and NAME.npz")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, help="start a local Dask cluster of N worker processes")
    where.add_argument("--scheduler", help="join a running Dask scheduler (tcp://HOST:PORT)")
    a = p.parse_args(argv)
    if a.workers is not None and a.workers < 1:
        p.error("--workers: must be at least 1")
    try:
        jobs = read_jobs(a.jobs)
    except JobFileError as e:
        print(f"vkscan.batch: {e}", file=sys.stderr)
        return 2
    done, skipped, failed = run(jobs, a.out, a.workers, a.scheduler)
    print(f"vkscan.batch: {done} rendered, {skipped} skipped, {len(failed)} failed"
          + (f" ({', '.join(failed)})" if failed else ""), file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
