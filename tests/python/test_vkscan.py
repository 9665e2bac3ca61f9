"""The Python module against the command line, closed forms and bad input."""
import os
import resource
import subprocess
import threading
import zlib

import numpy as np
import pytest

import vkscan

EXE = os.environ["VKSCAN_EXE"]
SCENES = os.environ["VKSCAN_SCENES"]
BUNNY = os.environ.get("VKSCAN_BUNNY", "/usr/share/glmark2/models/bunny.obj")
W, H = 160, 96


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    channels = 3 if kind == b"PF" else 1
    return data.reshape(h, w, channels)[::-1].squeeze()  # PFM rows run bottom to top


def read_png_rgb(path):
    """An 8-bit RGB or RGBA PNG (as vkscan writes them) decoded with zlib: RGB, rows top to bottom."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w, h, bpp = 8, b"", 0, 0, 4
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], "big")
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h = int.from_bytes(body[:4], "big"), int.from_bytes(body[4:8], "big")
            assert body[8] == 8 and body[9] in (2, 6), "8-bit RGB or RGBA"
            bpp = 3 if body[9] == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(h, 1 + bpp * w)
    out = np.zeros((h, bpp * w), np.int32)
    for y in range(h):
        kind, line = raw[y, 0], raw[y, 1:].astype(np.int32)
        up = out[y - 1] if y else np.zeros(bpp * w, np.int32)
        row = np.zeros(bpp * w, np.int32)
        for x in range(bpp * w):
            left = row[x - bpp] if x >= bpp else 0
            corner = up[x - bpp] if x >= bpp else 0
            if kind == 0:
                pred = 0
            elif kind == 1:
                pred = left
            elif kind == 2:
                pred = up[x]
            elif kind == 3:
                pred = (left + up[x]) // 2
            else:
                pa, pb, pc = abs(up[x] - corner), abs(left - corner), abs(left + up[x] - 2 * corner)
                pred = left if pa <= pb and pa <= pc else up[x] if pb <= pc else corner
            row[x] = (line[x] + pred) & 255
        out[y] = row
    return out.reshape(h, w, bpp)[:, :, :3].astype(np.uint8)


@pytest.fixture(scope="module")
def renderer():
    return vkscan.Renderer(W, H)


def cli(args, tmp_path):
    r = subprocess.run([EXE] + args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


CAMERA = dict(eye=(0.4, 1.2, 4.5), target=(0, 0.3, 0), up=(0, 1, 0), fovy=40, near=0.5, far=20)


def camera_flags():
    c = CAMERA
    return ["--eye", ",".join(map(str, c["eye"])), "--target", ",".join(map(str, c["target"])),
            "--up", ",".join(map(str, c["up"])), "--fovy", str(c["fovy"]), "--near", str(c["near"]),
            "--far", str(c["far"])]


@pytest.mark.parametrize("scene", ["showcase.json", "textured.json", "bunny"])
def test_every_aov_equals_the_cli(renderer, tmp_path, scene):
    path = BUNNY if scene == "bunny" else os.path.join(SCENES, scene)
    out = renderer.render(vkscan.Scene.load(path), vkscan.Camera.look_at(**CAMERA),
                          aovs=("color", "linear", "depth", "ids", "object", "normal", "albedo"))
    files = {n: str(tmp_path / f"{n}.pfm") for n in ("depth", "ids", "object", "color", "normal", "albedo")}
    args = ["render", path, "-o", str(tmp_path / "cli.exr"), "--width", str(W), "--height", str(H)] + camera_flags()
    for name, f in files.items():
        args += ["--aov", f"{name}={f}"]
    cli(args, tmp_path)
    cli(["render", path, "-o", str(tmp_path / "cli.png"), "--width", str(W), "--height", str(H)] + camera_flags(),
        tmp_path)
    assert np.array_equal(read_pfm(files["depth"]), out["depth"])
    assert np.array_equal(read_pfm(files["ids"]).astype(np.uint32), out["ids"])
    assert np.array_equal(read_pfm(files["object"]).astype(np.uint32), out["object"])
    assert np.array_equal(read_pfm(files["color"]), out["linear"])
    assert np.array_equal(read_pfm(files["normal"]), out["normal"])
    assert np.array_equal(read_pfm(files["albedo"]), out["albedo"])
    assert out["color"].dtype == np.uint8 and out["color"].shape == (H, W, 3)
    # The 8-bit image: the CLI's PNG's pixels, and encoded, the CLI's PNG itself.
    assert np.array_equal(read_png_rgb(str(tmp_path / "cli.png")), out["color"])
    assert vkscan.encode_png(out["color"]) == (tmp_path / "cli.png").read_bytes()
    assert out["object"].max() >= 1 and (out["object"] == 0).any()


def look_at_pose(eye, target, up):
    """The OpenCV camera-to-world matrix of a look-at camera (x right, y down, z forward)."""
    eye, target, up = map(np.asarray, (eye, target, up))
    z = (target - eye) / np.linalg.norm(target - eye)
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = x, y, z, eye
    return pose


def test_intrinsics_equal_the_look_at_camera_they_describe(renderer):
    scene = vkscan.Scene.load(os.path.join(SCENES, "showcase.json"))
    c = CAMERA
    fy = H / (2 * np.tan(np.radians(c["fovy"]) / 2))
    pose = look_at_pose(c["eye"], c["target"], c["up"])
    for convention, p in (("opencv", pose), ("opengl", pose @ np.diag([1.0, -1.0, -1.0, 1.0]))):
        cam = vkscan.Camera.from_intrinsics(fy, fy, (W - 1) / 2, (H - 1) / 2, p, c["near"], c["far"], convention)
        a = renderer.render(scene, cam, aovs=("ids", "depth"))
        b = renderer.render(scene, vkscan.Camera.look_at(**c), aovs=("ids", "depth"))
        # The same camera up to float rounding of the two matrices: ids may
        # differ only where an edge passes within rounding of a pixel centre,
        # and depth by a few 1e-4 where a surface is seen at a grazing angle
        # (a focal length or centre off by one pixel moves it by percents).
        assert np.mean(a["ids"] != b["ids"]) < 0.002, convention
        same = a["ids"] == b["ids"]
        assert np.allclose(a["depth"][same], b["depth"][same], rtol=1e-3, atol=1e-7)


def plane_facing_camera(distance, half=1.0):
    v = np.array([[-half, -half, -distance], [half, -half, -distance], [half, half, -distance],
                  [-half, half, -distance]], np.float32)
    f = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)
    return v, f


def test_z_is_the_distance_along_the_view_axis_and_intrinsics_project_onto_their_pixel(renderer):
    s = vkscan.Scene()
    v, f = plane_facing_camera(3.0, half=2.0)
    s.add_mesh(v, f)
    # An off-centre principal point and fx != fy: the camera at the origin looking down -z (OpenCV z forward).
    fx, fy, cx, cy = 150.0, 140.0, 70.0, 40.0
    pose = np.diag([1.0, -1.0, -1.0, 1.0])
    out = renderer.render(s, vkscan.Camera.from_intrinsics(fx, fy, cx, cy, pose, 0.5, 10.0), aovs=("z", "ids"))
    drawn = out["ids"] != 0
    assert drawn.mean() > 0.5
    assert np.allclose(out["z"][drawn], 3.0, rtol=1e-5), (out["z"][drawn].min(), out["z"][drawn].max())
    assert (out["z"][~drawn] == 0).all()
    # The plane's corner (2, 2, -3) in OpenCV camera space is (2, -2, 3): u = fx 2/3 + cx, v = -fy 2/3 + cy.
    # A point a little inside each corner lands on a pixel the plane covers; a little outside, on background.
    for (X, Y), inside in (((1.9, 1.9), True), ((2.1, 1.9), False), ((-1.9, -1.9), True), ((-1.9, -2.1), False)):
        u, v_ = fx * X / 3 + cx, fy * -Y / 3 + cy
        i, j = int(round(u)), int(round(v_))
        if 0 <= i < W and 0 <= j < H:
            assert drawn[j, i] == inside, (X, Y, i, j)


def sphere_arrays(rings=10, segments=20):
    v = [(0, 1, 0)]
    for j in range(1, rings):
        th = np.pi * j / rings
        for i in range(segments):
            ph = 2 * np.pi * i / segments
            v.append((np.sin(th) * np.cos(ph), np.cos(th), -np.sin(th) * np.sin(ph)))
    v.append((0, -1, 0))
    at = lambda j, i: 1 + (j - 1) * segments + i % segments
    f = [(0, at(1, i), at(1, i + 1)) for i in range(segments)]
    for j in range(1, rings - 1):
        for i in range(segments):
            f += [(at(j, i), at(j + 1, i), at(j + 1, i + 1)), (at(j, i), at(j + 1, i + 1), at(j, i + 1))]
    south = len(v) - 1
    f += [(south, at(rings - 1, i + 1), at(rings - 1, i)) for i in range(segments)]
    return np.array(v, np.float32), np.array(f, np.uint32)


def test_a_scene_from_arrays_equals_the_same_mesh_from_an_obj_file(renderer, tmp_path):
    v, f = sphere_arrays()
    obj = tmp_path / "sphere.obj"
    with open(obj, "w") as out:
        for p in v:
            out.write("v %r %r %r\n" % tuple(float(x) for x in p))
        for t in f:
            out.write("f %d %d %d\n" % tuple(int(x) + 1 for x in t))
    built = vkscan.Scene()
    built.add_mesh(v, f)
    cam = vkscan.Camera.look_at((0.5, 0.8, 3.2), (0, 0, 0), near=0.5, far=10)
    a = renderer.render(built, cam, aovs=("color", "ids", "depth", "normal"))
    b = renderer.render(vkscan.Scene.load(str(obj)), cam, aovs=("color", "ids", "depth", "normal"))
    for k in a:
        assert np.array_equal(a[k], b[k]), k


def test_objects_move_and_go_between_frames(renderer):
    s = vkscan.Scene()
    v, f = sphere_arrays(6, 12)
    left = s.add_mesh(v, f, transform=np.array([[0.5, 0, 0, -1], [0, 0.5, 0, 0], [0, 0, 0.5, 0], [0, 0, 0, 1]]))
    right = s.add_mesh(v, f, material={"Od": [0.9, 0.2, 0.1]})
    assert (left, right) == (0, 1) and s.object_count == 2
    cam = vkscan.Camera.look_at((0, 0, 5), (0, 0, 0), near=1, far=10)
    both = renderer.render(s, cam, aovs=("object",))["object"]
    assert set(np.unique(both)) == {0, 1, 2}
    s.set_transform(right, np.array([[0.5, 0, 0, 1], [0, 0.5, 0, 0], [0, 0, 0.5, 0], [0, 0, 0, 1]]))
    moved = renderer.render(s, cam, aovs=("object",))["object"]
    assert (moved[:, W // 2 + 10:] == 2).any() and not (moved[:, : W // 2 - 10] == 2).any()
    s.remove(left)
    gone = renderer.render(s, cam, aovs=("object",))["object"]
    assert set(np.unique(gone)) == {0, 2}, "the other object keeps its number"


def test_a_hundred_frames_create_no_pipeline_after_the_first_and_keep_memory_flat():
    r = vkscan.Renderer(W, H)
    scene = vkscan.Scene.load(BUNNY)
    cam = vkscan.Camera.look_at((0.2, 0.3, 2.5), (0, 0.1, 0), near=0.5, far=10)
    first = r.render(scene, cam, aovs=("color", "depth"))
    made = r.pipelines_created
    assert made > 0
    rss = []
    for k in range(100):
        out = r.render(scene, cam, aovs=("color", "depth"))
        if k in (9, 99):
            rss.append(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    assert r.pipelines_created == made
    assert np.array_equal(out["color"], first["color"])
    assert rss[1] - rss[0] < 8 * 1024, f"peak memory grew by {rss[1] - rss[0]} KiB over 90 frames"


def test_bad_input_is_refused_with_the_arguments_name(renderer, tmp_path):
    s = vkscan.Scene()
    v, f = plane_facing_camera(3.0)
    cases = [
        (lambda: s.add_mesh(v[:, :2], f), "vertices: expected shape (N, 3)"),
        (lambda: s.add_mesh(v.astype(str), f), "vertices: expected numbers"),
        (lambda: s.add_mesh(np.where(v == v[0, 0], np.nan, v), f), "vertices: row 0 is not finite"),
        (lambda: s.add_mesh(v, f + 4), "faces: row 0 names vertex 4 of 4"),
        (lambda: s.add_mesh(v, f.astype(np.float32)), "faces: expected integers"),
        (lambda: s.add_mesh(v, f.astype(np.int64) - 1), "faces: negative index"),
        (lambda: s.add_mesh(v, f, normals=v[:2]), "normals: expected one per vertex"),
        (lambda: s.add_mesh(v, f, transform=np.eye(3)), "transform: expected shape (N, 4)"),
        (lambda: s.add_mesh(v, f, material={"kd": "much"}), "material: /kd"),
        (lambda: s.add_mesh(v, f, material={"colour": [1, 0, 0]}), "colour"),
        (lambda: s.set_transform(7, np.eye(4)), "set_transform: no object 7"),
        (lambda: s.add_light({"type": "laser"}), "light: /type"),
        (lambda: vkscan.Camera.look_at((0, 0, 0), (0, 0, 1), fovy=200), "fovy"),
        (lambda: vkscan.Camera.from_intrinsics(100, 100, 50, 50, np.eye(4), 0.1, 10, "directx"), "convention"),
        (lambda: vkscan.Camera.from_intrinsics(100, 100, 50, 50, 2 * np.eye(4), 0.1, 10), "pose"),
        (lambda: vkscan.Camera.from_intrinsics(100, 100, 50, 50, np.eye(4), 1, 0.5), "far"),
        (lambda: renderer.render(s, vkscan.Camera.look_at((0, 0, 1), (0, 0, 0)), aovs=("colour",)), "aovs"),
        (lambda: vkscan.Renderer(0, 10), "width"),
    ]
    for call, message in cases:
        with pytest.raises(ValueError) as e:
            call()
        assert message in str(e.value), (message, str(e.value))
    with pytest.raises(FileNotFoundError):
        vkscan.Scene.load(str(tmp_path / "missing.obj"))
    bad = tmp_path / "bad.json"
    bad.write_text('{"objects": [{"prototype": "cube"}], "camera": {"fovy": 500}}')
    cli_message = subprocess.run([EXE, "render", str(bad), "-o", str(tmp_path / "x.png")], capture_output=True,
                                 text=True).stderr.strip()
    with pytest.raises(RuntimeError) as e:
        vkscan.Scene.load(str(bad))
    assert str(e.value) in cli_message and str(e.value)


def test_the_default_camera_is_the_clis(renderer, tmp_path):
    path = os.path.join(SCENES, "showcase.json")
    out = renderer.render(vkscan.Scene.load(path), vkscan.Camera.default(), aovs=("ids",))
    ids = str(tmp_path / "ids.pfm")
    cli(["render", path, "-o", str(tmp_path / "x.png"), "--width", str(W), "--height", str(H), "--aov", f"ids={ids}"],
        tmp_path)
    assert np.array_equal(read_pfm(ids).astype(np.uint32), out["ids"])


def test_frames_from_several_threads_take_turns(renderer):
    import threading
    scene = vkscan.Scene.load(BUNNY)
    cams = [vkscan.Camera.look_at((2 * np.sin(a), 0.5, 2 * np.cos(a)), (0, 0, 0), near=0.5, far=10)
            for a in np.linspace(0, 3, 6)]
    alone = [renderer.render(scene, c, aovs=("color", "ids")) for c in cams]
    together = [None] * len(cams)

    def work(k):
        together[k] = renderer.render(scene, cams[k], aovs=("color", "ids"))

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(cams))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, together):
        assert np.array_equal(a["color"], b["color"]) and np.array_equal(a["ids"], b["ids"])


def test_settings_equal_the_clis_flags_and_the_cpu_reference_its_backend(renderer, tmp_path):
    path = os.path.join(SCENES, "showcase.json")
    scene = vkscan.Scene.load(path)
    cam = vkscan.Camera.look_at(**CAMERA)
    settings = dict(shading="flat", wireframe="overlay", tonemap="reinhard", exposure=0.5, shadows=False,
                    line_color=(1, 0.5, 0), line_width=2, cull="none", texture_filter="trilinear")
    flags = ["--shading", "flat", "--wireframe", "overlay", "--tonemap", "reinhard", "--exposure", "0.5",
             "--shadows", "off", "--line-color", "1,0.5,0", "--line-width", "2", "--cull", "none",
             "--texture-filter", "trilinear"]
    base = ["render", path, "--width", str(W), "--height", str(H)] + camera_flags()
    out = renderer.render(scene, cam, **settings)["color"]
    cli(base + flags + ["-o", str(tmp_path / "flags.png")], tmp_path)
    assert np.array_equal(read_png_rgb(str(tmp_path / "flags.png")), out)
    assert not np.array_equal(renderer.render(scene, cam)["color"], out), "the settings change the picture"
    cpu = vkscan.Renderer(W, H, device="cpu")
    assert cpu.device_name == "cpu reference" and cpu.pipelines_created == 0
    cli(base + ["--backend", "cpu", "-o", str(tmp_path / "cpu.png")], tmp_path)
    assert np.array_equal(read_png_rgb(str(tmp_path / "cpu.png")), cpu.render(scene, cam)["color"])


def test_shadow_maps_equal_the_clis(renderer, tmp_path):
    path = os.path.join(SCENES, "showcase.json")
    maps = renderer.render(vkscan.Scene.load(path), vkscan.Camera.look_at(**CAMERA), aovs=("shadow",))["shadow"]
    casting = [k for k, m in enumerate(maps) if m is not None]
    assert casting, "showcase.json has shadow-casting lights"
    for k in casting[:2]:
        f = str(tmp_path / f"shadow{k}.pfm")
        cli(["render", path, "-o", str(tmp_path / "x.png"), "--width", str(W), "--height", str(H)] + camera_flags() +
            ["--aov", f"shadow:{k}={f}"], tmp_path)
        assert maps[k].dtype == np.float32 and np.array_equal(read_pfm(f), maps[k])
        assert 0 < maps[k].max() <= 1


def test_color_is_the_renderers_own_buffer_and_bad_settings_are_refused(renderer):
    s = vkscan.Scene()
    v, f = plane_facing_camera(3.0)
    s.add_mesh(v, f)
    cam = vkscan.Camera.look_at((0, 0, 1), (0, 0, -3), near=0.5, far=10)
    color = renderer.render(s, cam)["color"]
    assert not color.flags.owndata and color.base is not None, "a view, no copy"
    assert color.strides == (4 * W, 4, 1)
    cases = [(dict(shading="glossy"), "shading: 'glossy' is not flat, gouraud or phong"),
             (dict(wireframe="dotted"), "wireframe"), (dict(exposure=float("nan")), "exposure: must be finite"),
             (dict(line_width=0), "line_width"), (dict(line_color=(1, 2)), "line_color"),
             (dict(shading=3), "shading: expected a name")]
    for kw, message in cases:
        with pytest.raises(ValueError) as e:
            renderer.render(s, cam, **kw)
        assert message in str(e.value), (message, str(e.value))
    for device in ("gpu", 1.5):
        with pytest.raises(ValueError) as e:
            vkscan.Renderer(W, H, device=device)
        assert "device" in str(e.value)


def test_images_kept_stay_theirs_and_outlive_the_renderer():
    """The color array is the renderer's own buffer: frames kept at once each
    keep their own, a later frame never writes into an earlier one's, and the
    arrays stay valid after the renderer is gone."""
    r = vkscan.Renderer(W, H)
    scene = vkscan.Scene.load(BUNNY)
    cams = [vkscan.Camera.look_at((2 * np.sin(a), 0.4, 2 * np.cos(a)), (0, 0.1, 0), near=0.5, far=10)
            for a in (0.0, 1.0, 2.0)]
    copies = [r.render(scene, c)["color"].copy() for c in cams]
    kept = [r.render(scene, c)["color"] for c in cams]  # all three alive together
    assert len({k.__array_interface__["data"][0] for k in kept}) == 3, "three buffers"
    for k, c in zip(kept, copies):
        assert np.array_equal(k, c)
    del r
    import gc
    gc.collect()
    for k, c in zip(kept, copies):
        assert np.array_equal(k, c), "valid after the renderer is gone"
    assert not np.array_equal(copies[0], copies[1])


def test_motion_is_the_exact_displacement_of_camera_and_object_motion(renderer):
    """A plane 3 units ahead, seen by a pinhole camera: moving the camera (or
    the object) by d = 0.3 across the view moves every point of the plane by
    fx d / 3 pixels in the image, the other way."""
    fx, fy, cx, cy = 120.0, 120.0, (W - 1) / 2, (H - 1) / 2

    def pose(x):
        p = np.diag([1.0, -1.0, -1.0, 1.0])  # OpenCV axes looking down -z
        p[0, 3] = x
        return p

    cam = lambda x: vkscan.Camera.from_intrinsics(fx, fy, cx, cy, pose(x), 0.5, 10.0)
    s = vkscan.Scene()
    v, f = plane_facing_camera(3.0, half=4.0)
    s.add_mesh(v, f)
    still = renderer.render(s, cam(0.0), aovs=("motion",))["motion"]
    assert still.shape == (H, W, 2) and still.dtype == np.float32 and (still == 0).all()
    # The camera was 0.3 to the right: a point now at u was at u - fx 0.3 / 3.
    moved = renderer.render(s, cam(0.0), aovs=("motion", "ids"), previous_camera=cam(0.3))
    drawn = moved["ids"] != 0
    assert drawn.all()
    assert np.allclose(moved["motion"][..., 0], -fx * 0.1, atol=1e-3)
    assert np.allclose(moved["motion"][..., 1], 0, atol=1e-3)
    # The object was 0.3 to the left of where it is now: the same picture of motion.
    s2 = vkscan.Scene()
    i = s2.add_mesh(v, f)
    other = s2.add_mesh(v * np.float32(0.05) + np.float32([0, 0, -1.0]), f)  # a small square nearer, still
    left = np.eye(4)
    left[0, 3] = -0.3
    out = renderer.render(s2, cam(0.0), aovs=("motion", "object"), previous_transforms=[left, np.eye(4)])
    on_plane = out["object"] == i + 1
    assert on_plane.mean() > 0.5 and (out["object"] == other + 1).any()
    assert np.allclose(out["motion"][on_plane][:, 0], -fx * 0.1, atol=1e-3)
    assert (out["motion"][out["object"] == other + 1] == 0).all()
    with pytest.raises(ValueError) as e:
        renderer.render(s2, cam(0.0), aovs=("motion",), previous_transforms=[left])
    assert "previous transforms" in str(e.value)


def test_a_posed_scene_renders_the_clis_animation_frame(renderer, tmp_path):
    path = os.path.join(SCENES, "animated.json")
    scene = vkscan.Scene.load(path)
    (animation,) = scene.animations
    assert animation["name"] == "spin" and animation["frames"] == (0, 48) and animation["fps"] == 24
    assert scene.frame_range("spin") == (0, 48)
    assert scene.frame_time(0, 12) == 0.5
    rest = scene.transform(1)
    scene.pose("spin", scene.frame_time("spin", 12))
    # The box turned 90 degrees about +y at 0.5 s (half of the 180 degrees to 1 s), after its own transform.
    turned = scene.transform(1)
    quarter = np.array([[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]], float)
    assert np.allclose(turned, quarter @ rest, atol=1e-6)
    out = renderer.render(scene, vkscan.Camera.default(), aovs=("color",))
    frame = str(tmp_path / "f{frame}.png")
    cli(["render", path, "-o", frame, "--width", str(W), "--height", str(H), "--frames", "12:13"], tmp_path)
    assert np.array_equal(read_png_rgb(str(tmp_path / "f12.png")), out["color"])
    with pytest.raises(ValueError, match="the scene's animations are 0 'spin'"):
        scene.pose("walk", 0)


def srgb8(c):
    c = np.clip(c, 0, 1)
    return np.round(255 * np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055))


def test_a_point_cloud_from_arrays_shows_its_colors(renderer):
    s = vkscan.Scene()
    points = np.array([[-0.5, 0, 0], [0.5, 0, 0], [0, 0.5, 0]], dtype=np.float32)
    rgb = np.array([[1, 0, 0], [0, 1, 0], [0.2, 0.4, 0.8]], dtype=np.float32)
    assert s.add_mesh(points, colors=rgb) == 0
    cam = vkscan.Camera.look_at((0, 0, 4), (0, 0, 0), near=1, far=10)
    out = renderer.render(s, cam, aovs=("color", "ids", "object"), point_size=3, point_shape="square")
    ids, color = out["ids"], out["color"]
    assert len(np.unique(ids)) == 4, "the background and three points"
    assert (out["object"][ids != 0] == 1).all()
    for k in range(3):
        pixels = color[ids == ids[ids != 0].min() + k]
        assert len(pixels) == 9, "a 3 x 3 square each"
        assert (np.abs(pixels.astype(float) - srgb8(rgb[k])) <= 1).all()
    with pytest.raises(ValueError, match="colors: expected one per vertex"):
        s.add_mesh(points, colors=rgb[:2])
    with pytest.raises(ValueError, match="point_shape"):
        renderer.render(s, cam, point_shape="star")


def test_vertex_colors_replace_the_materials_od(renderer):
    s = vkscan.Scene()
    v = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float32)
    f = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)
    white = np.ones((4, 3), dtype=np.float32)
    s.add_mesh(v, f, colors=0.5 * white, material={"Od": [1, 0, 0]})
    s.add_light({"type": "ambient", "intensity": 1.0})
    cam = vkscan.Camera.look_at((0, 0, 4), (0, 0, 0), near=1, far=10)
    albedo = renderer.render(s, cam, aovs=("albedo", "ids"))
    seen = albedo["albedo"][albedo["ids"] != 0]
    assert len(seen) > 100 and np.allclose(seen, 0.5, atol=1e-5), "the vertices' gray, not the material's red"


def test_encode_png_takes_any_layout_and_refuses_what_is_not_rgb8(renderer, tmp_path):
    color = renderer.render(vkscan.Scene.load(os.path.join(SCENES, "showcase.json")), vkscan.Camera.look_at(**CAMERA))["color"]
    for layout in (np.ascontiguousarray(color), np.asfortranarray(color), color[::-1, ::-1], color[:, :, ::-1]):
        path = tmp_path / "layout.png"
        path.write_bytes(vkscan.encode_png(layout))
        assert np.array_equal(read_png_rgb(str(path)), layout)
    for bad in (color.astype(np.float32), color[:, :, :2], color[:, :, 0], np.zeros((0, 4, 3), np.uint8), "pixels"):
        with pytest.raises(ValueError, match="rgb"):
            vkscan.encode_png(bad)


def test_renderers_on_several_threads_render_what_one_renders_alone():
    scene = vkscan.Scene.load(BUNNY)
    cams = [vkscan.Camera.look_at((3 * np.sin(a), 1.5, 3 * np.cos(a)), (0, 0.5, 0)) for a in np.linspace(0, 6, 4)]
    alone = vkscan.Renderer(96, 72)
    want = [alone.render(scene, c, ("color", "depth")) for c in cams]
    wrong = []

    def work(k):
        r = vkscan.Renderer(96, 72)
        for _ in range(3):
            for i, c in enumerate(cams):
                out = r.render(scene, c, ("color", "depth"))
                if not (np.array_equal(out["color"], want[i]["color"]) and np.array_equal(out["depth"], want[i]["depth"])):
                    wrong.append((k, i))

    threads = [threading.Thread(target=work, args=(k,), daemon=True) for k in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not any(t.is_alive() for t in threads), "a thread's frames never finished"
    assert wrong == []
