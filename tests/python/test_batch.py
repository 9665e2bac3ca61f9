"""python3 -m vkscan.batch: the same files in-process and on a Dask cluster,
failures by name, resuming, and a bad job file's message."""
import json
import socket
import time
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import vkscan

BUNNY = os.environ.get("VKSCAN_BUNNY", "/usr/share/glmark2/models/bunny.obj")
SCENES = os.environ["VKSCAN_SCENES"]


def turntable_jobs(n=24):
    jobs = []
    for k in range(n):
        a = 2 * math.pi * k / n
        scene = BUNNY if k % 2 == 0 else os.path.join(SCENES, "showcase.json")
        jobs.append({"name": f"view_{k:03d}", "scene": scene, "width": 64, "height": 48,
                     "camera": {"eye": [3 * math.sin(a), 1.0, 3 * math.cos(a)], "target": [0, 0.3, 0],
                                "near": 0.5, "far": 20},
                     "aovs": ["color", "depth", "object"]})
    jobs[min(5, n - 1)]["camera"] = {"fx": 60.0, "fy": 60.0, "cx": 31.5, "cy": 23.5, "near": 0.5, "far": 20,
                         "pose": [[1, 0, 0, 0], [0, -1, 0, 0.3], [0, 0, -1, 3], [0, 0, 0, 1]]}
    return jobs


def batch(*args):
    return subprocess.run([sys.executable, "-m", "vkscan.batch", *args], capture_output=True, text=True, timeout=600)


def files_of(folder):
    return {name: open(os.path.join(folder, name), "rb").read() for name in sorted(os.listdir(folder))}


def test_two_workers_and_one_process_write_the_same_files(tmp_path):
    jobs = tmp_path / "jobs.json"
    jobs.write_text(json.dumps(turntable_jobs()))
    alone, cluster = tmp_path / "alone", tmp_path / "cluster"
    r = batch(str(jobs), "--out", str(alone))
    assert r.returncode == 0, r.stderr
    r = batch(str(jobs), "--out", str(cluster), "--workers", "2")
    assert r.returncode == 0, r.stderr
    a, b = files_of(alone), files_of(cluster)
    assert len(a) == 48 and sorted(a) == sorted(b)
    for name in a:
        assert a[name] == b[name], name
    arrays = np.load(alone / "view_000.npz")
    assert sorted(arrays.files) == ["color", "depth", "object"]
    assert arrays["color"].shape == (48, 64, 3) and arrays["object"].dtype == np.uint32
    assert arrays["object"].max() == 1 and (arrays["depth"] > 0).any()
    # The PNG is the one `vkscan render` writes for the job's pixels.
    assert (alone / "view_000.png").read_bytes() == vkscan.encode_png(arrays["color"])


def test_a_failed_job_is_named_the_rest_complete_and_a_rerun_skips_the_done(tmp_path):
    jobs = turntable_jobs(6)
    jobs[2]["scene"] = str(tmp_path / "no_such_scene.obj")
    path = tmp_path / "jobs.json"
    path.write_text(json.dumps({"jobs": jobs}))
    out = tmp_path / "out"
    r = batch(str(path), "--out", str(out))
    assert r.returncode == 1
    assert "view_002: " in r.stderr and "no_such_scene.obj" in r.stderr, r.stderr
    assert "5 rendered, 0 skipped, 1 failed (view_002)" in r.stderr
    assert len(os.listdir(out)) == 10, "no file, and no temporary, for the failed job"
    before = {n: os.stat(out / n).st_mtime_ns for n in os.listdir(out)}
    jobs[2]["scene"] = BUNNY
    path.write_text(json.dumps({"jobs": jobs}))
    r = batch(str(path), "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "5 of 6 jobs already done" in r.stderr and "1 rendered, 5 skipped, 0 failed" in r.stderr
    assert all(os.stat(out / n).st_mtime_ns == t for n, t in before.items()), "done jobs are not rewritten"


@pytest.mark.parametrize("jobs, message", [
    ("[]", "expected a list of jobs"),
    ('[{"name": "a", "scene": "x.obj"}]', "/0: missing 'camera'"),
    ('[{"name": "a/b", "scene": "x.obj", "camera": {"eye": [0, 0, 1], "target": [0, 0, 0]}}]', "/0/name"),
    ('[{"name": "a", "scene": "x.obj", "camera": {"eye": [0, 0, 1], "target": [0, 0, 0]}, "width": 0}]',
     "/0/width"),
    ('[{"name": "a", "scene": "x.obj", "camera": {"eye": [0, 0, 1]}}]', "/0/camera: missing 'target'"),
    ('[{"name": "a", "scene": "x.obj", "camera": {"fx": 1, "eye": [0, 0, 1]}}]', "/0/camera/eye: unknown key"),
    ('[{"name": "a", "scene": "x.obj", "camera": {"eye": [0, 0, 1], "target": [0, 0, 0]}, "aovs": ["rgb"]}]',
     "/0/aovs"),
    ('[{"name": "a", "scene": "x.obj", "camera": {"eye": [0, 0, 1], "target": [0, 0, 0]}, "size": 3}]',
     "/0/size: unknown key"),
    ('{"jobs": [', "jobs.json:1: "),
])
def test_a_bad_job_file_gets_one_message_and_exit_code_2(tmp_path, jobs, message):
    path = tmp_path / "jobs.json"
    path.write_text(jobs)
    r = batch(str(path), "--out", str(tmp_path / "out"))
    assert r.returncode == 2
    assert message in r.stderr and str(path) in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()


def test_the_examples_run(tmp_path):
    root = os.path.dirname(SCENES)
    out = tmp_path / "turntable.npz"
    r = subprocess.run([sys.executable, os.path.join(root, "examples", "turntable.py"), BUNNY, str(out), "--views",
                        "4", "--size", "64x48"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    d = np.load(out)
    assert d["color"].shape == (4, 48, 64, 3) and d["object"].shape == (4, 48, 64) and d["poses"].shape == (4, 4, 4)
    assert (d["object"] == 1).any() and (d["z"][d["object"] == 1] > 0).all()
    from vkscan.batch import read_jobs
    jobs = read_jobs(os.path.join(root, "examples", "dataset_jobs.json"))
    assert [j["name"] for j in jobs] == ["showcase_front", "showcase_side", "bunny_pinhole"]


def test_a_running_cluster_joined_by_its_address_writes_the_same_files(tmp_path):
    """dask-scheduler and dask-worker as the README starts them, then --scheduler ADDRESS."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ)  # the workers run elsewhere: the module's folder as an absolute path
    env["PYTHONPATH"] = os.pathsep.join(os.path.abspath(p) for p in env.get("PYTHONPATH", "").split(os.pathsep) if p)
    procs = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                               "--port", str(port), "--dashboard-address", ":0"], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        time.sleep(3)
        procs.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nworkers",
                                       "1", "--nthreads", "1"], cwd=str(tmp_path), env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        jobs = tmp_path / "jobs.json"
        jobs.write_text(json.dumps(turntable_jobs(4)))
        r = batch(str(jobs), "--out", str(tmp_path / "cluster"), "--scheduler", address)
        assert r.returncode == 0, r.stderr
        r = batch(str(jobs), "--out", str(tmp_path / "alone"))
        assert r.returncode == 0, r.stderr
        assert files_of(tmp_path / "cluster") == files_of(tmp_path / "alone")
    finally:
        for p in reversed(procs):
            p.terminate()
            p.wait(timeout=30)
