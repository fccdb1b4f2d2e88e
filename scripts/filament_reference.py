#!/usr/bin/env python3
"""Renders a glTF scene with Google Filament (through filly, its Python binding) the way
Penumbra's raster quality renders it, and times the frames: the counterpart of
`penumbra-bench passes --vs-filament DIR`. Run it through scripts/filament-reference.sh, which
provides build/filament-venv (filly 0.2.1, numpy, OpenEXR's Python bindings).

  scripts/filament-reference.sh --scene FILE.gltf|.glb --env FILE.exr|.hdr [--width 1280]
      [--height 720] [--frames 20] [--env-intensity 1] [--env-rotation 0]
      [--tonemap linear|agx|pbr_neutral] [--out DIR]

writes into DIR (default out/filament):
  filament.png   the last timed frame, 8-bit sRGB
  filament.json  the timings (median and fastest frame, each one), the size, scene, environment,
                 camera, tone mapping and versions, which `penumbra-bench passes --vs-filament
                 DIR` reads to render Penumbra's frame with the same inputs

What is matched to Penumbra's raster frame (docs/filament-comparison.md lists what cannot be):
  * camera: the one Penumbra uses, its scene's first perspective camera in Penumbra's order
    (the default scene's nodes depth first, in file order; it looks along the node's -z with its
    +y up), else Penumbra's framing camera (the bounding sphere of the world-space vertices in a
    vertical field of view of 0.8 rad, seen from (0, 0.35, 1) normalised); vertical field of
    view as given, aspect = width / height whatever the glTF's aspectRatio says, near and far
    planes as Penumbra's;
  * environment: the same texels (EXR through OpenEXR, half or float, R G B or Y; .hdr decoded
    as stb_image decodes it), non-finite and negative values made 0 as Penumbra makes
    non-finite ones; Filament's panorama is Penumbra's turned 180 degrees about +y (its image
    centre looks toward +z, Penumbra's toward -z), so the columns are rolled by half the width,
    which is that rotation texel for texel; shown as the skybox, as Penumbra's raster does;
    --env-intensity and --env-rotation as penumbra-render's (Filament's environment intensity
    and rotation about +y, which turns the same way as Penumbra's: +90 degrees takes +z to +x);
  * exposure: radiance x 1, Penumbra's EV 0: environment intensity 1 and camera EV100
    log2(1 / 1.2), Filament's exposure being 1 / (1.2 2^EV100);
  * tone mapping: linear (a clamp to [0, 1], Penumbra's none) by default; agx and pbr_neutral
    exist in both; sRGB encoding; no MSAA, FXAA, dithering, bloom, SSAO or shadows.

Timing: the first frame (shader compilation, the skybox) is timed apart; then each frame is
the wall clock of renderer.render() and RenderTarget.read(): submission, Filament's passes
on llvmpipe and the readback of the 8-bit image into a NumPy array, as Penumbra's frame time
includes the readback of its display image.
"""

from __future__ import annotations

import argparse
import base64
import contextlib
import json
import math
import os
import struct
import sys
import tempfile
import time
import zlib
from pathlib import Path

import numpy as np

PROG = "filament-reference.sh"
FILLY_VERSION = "0.2.1"
# filly 0.2.1's wheel carries its own build of Filament and names no Filament release in its
# metadata or binary, so none is claimed here.
TONEMAPS = {"linear": "none", "agx": "agx", "pbr_neutral": "pbr-neutral"}  # filly -> Penumbra


class InputError(Exception):
    """Bad input: one line naming the file or flag, exit 2."""


# glTF ---------------------------------------------------------------------------------------

def read_gltf(path: Path):
    """The JSON document and a function returning buffer i's bytes."""
    try:
        data = path.read_bytes()
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}")
    glb_bin = None
    if data[:4] == b"glTF":
        if len(data) < 20:
            raise InputError(f"{path}: truncated GLB header")
        length, kind = struct.unpack_from("<I4s", data, 12)
        if kind != b"JSON" or 20 + length > len(data):
            raise InputError(f"{path}: GLB without a JSON chunk")
        text = data[20 : 20 + length]
        rest = 20 + length + (-length % 4)
        if rest + 8 <= len(data):
            blen, bkind = struct.unpack_from("<I4s", data, rest)
            if bkind == b"BIN\x00":
                glb_bin = data[rest + 8 : rest + 8 + blen]
    else:
        text = data
    try:
        doc = json.loads(text)
    except (ValueError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: not valid glTF JSON ({e})")
    cache = {}

    def buffer(i):
        if i not in cache:
            b = doc["buffers"][i]
            uri = b.get("uri")
            if uri is None:
                if glb_bin is None:
                    raise InputError(f"{path}: buffer {i} has no uri and there is no GLB BIN chunk")
                cache[i] = glb_bin
            elif uri.startswith("data:"):
                cache[i] = base64.b64decode(uri.split(",", 1)[1])
            else:
                from urllib.parse import unquote
                try:
                    cache[i] = (path.parent / unquote(uri)).read_bytes()
                except OSError as e:
                    raise InputError(f"{path}: buffer {i} ({uri}): {e.strerror}")
        return cache[i]

    return doc, buffer


def local_matrix(node) -> np.ndarray:
    if "matrix" in node:
        return np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T  # column-major
    t = node.get("translation", [0.0, 0.0, 0.0])
    x, y, z, w = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = (x / n, y / n, z / n, w / n) if n > 1e-20 else (0.0, 0.0, 0.0, 1.0)
    s = node.get("scale", [1.0, 1.0, 1.0])
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3] = r * np.array(s)[None, :]
    m[:3, 3] = t
    return m


def walk(doc):
    """(node, world matrix) for the default scene's nodes, depth first in file order."""
    scenes = doc.get("scenes", [])
    roots = scenes[doc.get("scene", 0)]["nodes"] if scenes else range(len(doc.get("nodes", [])))
    nodes = doc.get("nodes", [])
    out = []

    def visit(i, parent):
        world = parent @ local_matrix(nodes[i])
        out.append((nodes[i], world))
        for c in nodes[i].get("children", []):
            visit(c, world)

    for r in roots:
        visit(r, np.eye(4))
    return out


def positions(doc, buffer, accessor_index) -> np.ndarray:
    """An accessor's float VEC3 data (or its min/max box corners for anything else)."""
    a = doc["accessors"][accessor_index]
    if a.get("componentType") == 5126 and "bufferView" in a and "sparse" not in a:
        v = doc["bufferViews"][a["bufferView"]]
        data = buffer(v["buffer"])
        start = v.get("byteOffset", 0) + a.get("byteOffset", 0)
        stride = v.get("byteStride", 12)
        count = a["count"]
        raw = np.frombuffer(data, dtype=np.uint8, count=stride * (count - 1) + 12, offset=start)
        rows = np.lib.stride_tricks.as_strided(raw, shape=(count, 12), strides=(stride, 1))
        return np.ascontiguousarray(rows).view("<f4").reshape(count, 3).astype(np.float64)
    lo, hi = a["min"], a["max"]
    return np.array([[(lo, hi)[(k >> j) & 1][j] for j in range(3)] for k in range(8)], dtype=np.float64)


def penumbra_camera(path: Path, aspect: float):
    """The camera penumbra-render and penumbra-bench use for this scene (camera 0)."""
    doc, buffer = read_gltf(path)
    placed = walk(doc)
    for node, world in placed:
        if "camera" not in node:
            continue
        cam = doc["cameras"][node["camera"]]
        if cam.get("type") != "perspective":
            continue  # Penumbra skips orthographic cameras too
        p = cam["perspective"]

        def axis(a):
            v = world[:3, :3] @ np.array(a, dtype=np.float64)
            n = np.linalg.norm(v)
            return v / n if n > 1e-20 else np.array(a, dtype=np.float64)

        position = world[:3, 3]
        znear = float(p["znear"])
        zfar = float(p["zfar"]) if p.get("zfar", 0) > 0 else max(1.0e5, znear * 1.0e6)
        return {"source": f"the scene's camera 0 ('{cam.get('name', node.get('name', ''))}')",
                "position": position.tolist(), "target": (position + axis([0, 0, -1])).tolist(),
                "up": axis([0, 1, 0]).tolist(), "yfov": float(p["yfov"]), "znear": znear, "zfar": zfar,
                "aspect": aspect}
    # Penumbra's framing camera (scene.cpp, framingCamera): every instance's vertices in world space.
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for node, world in placed:
        if "mesh" not in node:
            continue
        for prim in doc["meshes"][node["mesh"]]["primitives"]:
            if "POSITION" not in prim["attributes"]:
                continue
            p = positions(doc, buffer, prim["attributes"]["POSITION"])
            w = p @ world[:3, :3].T + world[:3, 3]
            lo, hi = np.minimum(lo, w.min(axis=0)), np.maximum(hi, w.max(axis=0))
    if not np.all(np.isfinite(lo)):
        lo = hi = np.zeros(3)
    yfov = 0.8
    centre = 0.5 * (lo + hi)
    radius = max(0.5 * float(np.linalg.norm(hi - lo)), 1e-3)
    distance = radius / math.sin(0.5 * yfov)
    d = np.array([0.0, 0.35, 1.0]) / math.hypot(0.35, 1.0)
    return {"source": "Penumbra's framing camera (the scene has no perspective camera)",
            "position": (centre + distance * d).tolist(), "target": centre.tolist(), "up": [0.0, 1.0, 0.0],
            "yfov": yfov, "znear": max(distance - radius, distance * 1e-3) * 0.5, "zfar": (distance + radius) * 2.0,
            "aspect": aspect}


# Environment maps ---------------------------------------------------------------------------

def read_exr(path: Path) -> np.ndarray:
    import OpenEXR

    try:
        with OpenEXR.File(str(path), separate_channels=True) as f:
            ch = {name: np.asarray(c.pixels, dtype=np.float32) for name, c in f.channels().items()}
    except Exception as e:  # OpenEXR raises plain exceptions for unreadable files
        raise InputError(f"{path}: not a readable EXR ({e})")
    if "Y" in ch:  # OpenEXR's RGBA interface: a Y channel makes the image grey
        return np.repeat(ch["Y"][..., None], 3, axis=2)
    if not any(k in ch for k in "RGB"):
        raise InputError(f"{path}: no R, G, B or Y channel (it has {', '.join(sorted(ch))})")
    shape = next(iter(ch.values())).shape
    return np.stack([ch.get(k, np.zeros(shape, np.float32)) for k in "RGB"], axis=2)


def read_hdr(path: Path) -> np.ndarray:
    """Radiance RGBE, flat or run-length encoded scanlines, "-Y H +X W", decoded as stb_image
    does (m 2^(e - 136), no half-step offset) so the texels are the ones Penumbra reads."""
    data = path.read_bytes()
    pos = 0

    def line():
        nonlocal pos
        end = data.find(b"\n", pos)
        if end < 0:
            raise InputError(f"{path}: not a readable Radiance HDR (its header ends early)")
        s = data[pos:end].decode("latin-1")
        pos = end + 1
        return s

    if line() not in ("#?RADIANCE", "#?RGBE"):
        raise InputError(f"{path}: not a readable Radiance HDR (no #?RADIANCE or #?RGBE)")
    fmt = None
    while True:
        s = line()
        if not s:
            break
        if s.startswith("FORMAT="):
            fmt = s
    if fmt != "FORMAT=32-bit_rle_rgbe":
        raise InputError(f"{path}: not a readable Radiance HDR (FORMAT is not 32-bit_rle_rgbe)")
    parts = line().split()
    if len(parts) != 4 or parts[0] != "-Y" or parts[2] != "+X":
        raise InputError(f"{path}: not a readable Radiance HDR (resolution line is not -Y H +X W)")
    h, w = int(parts[1]), int(parts[3])
    out = np.zeros((h, w, 4), np.uint8)
    for y in range(h):
        if w < 8 or w >= 32768 or data[pos : pos + 2] != b"\x02\x02" or data[pos + 2] & 0x80:
            out[y] = np.frombuffer(data, np.uint8, w * 4, pos).reshape(w, 4)  # flat
            pos += 4 * w
            continue
        pos += 4
        for c in range(4):
            x = 0
            while x < w:
                n = data[pos]
                pos += 1
                if n > 128:
                    out[y, x : x + n - 128, c] = data[pos]
                    pos += 1
                    x += n - 128
                else:
                    out[y, x : x + n, c] = np.frombuffer(data, np.uint8, n, pos)
                    pos += n
                    x += n
    e = out[..., 3].astype(np.int32)
    scale = np.where(e == 0, 0.0, np.ldexp(1.0, e - 136)).astype(np.float32)
    return out[..., :3].astype(np.float32) * scale[..., None]


def read_env(path: Path):
    try:
        head = path.read_bytes()[:4]
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}")
    if head == b"\x76\x2f\x31\x01":
        rgb, kind = read_exr(path), "EXR"
    elif head[:2] == b"#?":
        rgb, kind = read_hdr(path), "Radiance HDR"
    else:
        raise InputError(f"{path}: neither an EXR nor a Radiance .hdr file")
    h, w, _ = rgb.shape
    if w != 2 * h or not 2 <= h <= 4096:
        raise InputError(f"{path}: {w}x{h}; Filament (filly) takes a 2:1 panorama of height 2..4096")
    bad = ~np.isfinite(rgb).all(axis=2)
    rgb = np.where(bad[..., None], 0.0, rgb)
    negative = int((rgb < 0).any(axis=2).sum())
    rgb = np.maximum(rgb, 0.0).astype(np.float32)
    return rgb, kind, int(bad.sum()), negative


# Output -------------------------------------------------------------------------------------

def write_png(path: Path, rgb: np.ndarray):
    h, w, _ = rgb.shape
    raw = np.zeros((h, 1 + 3 * w), np.uint8)
    raw[:, 1:] = rgb.reshape(h, 3 * w)

    def chunk(kind, payload):
        return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload) & 0xFFFFFFFF)

    tmp = path.with_suffix(".tmp")
    tmp.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                    chunk(b"IDAT", zlib.compress(raw.tobytes(), 6)) + chunk(b"IEND", b""))
    tmp.replace(path)


@contextlib.contextmanager
def captured_stdout():
    """Filament logs its GL driver to the process's stdout from native code: keep those lines."""
    sys.stdout.flush()
    saved = os.dup(1)
    with tempfile.TemporaryFile(mode="w+b") as f:
        os.dup2(f.fileno(), 1)
        lines = []
        try:
            yield lines
        finally:
            os.dup2(saved, 1)
            os.close(saved)
            f.seek(0)
            lines += f.read().decode("utf-8", "replace").splitlines()


def positive(hi):
    def parse(s):
        try:
            v = int(s)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got '{s}'")
        if not 1 <= v <= hi:
            raise argparse.ArgumentTypeError(f"expected 1..{hi}, got {v}")
        return v

    return parse


class Parser(argparse.ArgumentParser):
    """A bad flag is one line (and exit 2), as penumbra-bench's are."""

    def error(self, message):
        print(f"{PROG}: error: {message} ({PROG} --help)", file=sys.stderr)
        sys.exit(2)


def main() -> int:
    ap = Parser(prog=PROG, description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", required=True, help="a glTF 2.0 scene, .gltf or .glb")
    ap.add_argument("--env", required=True, help="a lat-long environment, .exr or Radiance .hdr, 2:1")
    ap.add_argument("--width", type=positive(8192), default=1280)
    ap.add_argument("--height", type=positive(8192), default=720)
    ap.add_argument("--frames", type=positive(10000), default=20, help="timed frames after the first")
    ap.add_argument("--env-intensity", type=float, default=1.0, help="scales the environment (default 1)")
    ap.add_argument("--env-rotation", type=float, default=0.0,
                    help="turns the environment about +y, degrees, counter-clockwise seen from above (default 0)")
    ap.add_argument("--tonemap", choices=sorted(TONEMAPS), default="linear")
    ap.add_argument("--out", default="out/filament", help="output folder (made if missing)")
    a = ap.parse_args()

    scene_path, env_path, out = Path(a.scene), Path(a.env), Path(a.out)
    if not (math.isfinite(a.env_intensity) and 0.0 <= a.env_intensity <= 1e6):
        raise InputError(f"--env-intensity {a.env_intensity}: expected 0..1e6")
    if not (math.isfinite(a.env_rotation) and -3600.0 <= a.env_rotation <= 3600.0):
        raise InputError(f"--env-rotation {a.env_rotation}: expected -3600..3600 degrees")
    for flag, p in (("--scene", scene_path), ("--env", env_path)):
        if not p.is_file():
            raise InputError(f"{flag} {p}: no such file")
    camera = penumbra_camera(scene_path, a.width / a.height)
    env, env_format, non_finite, negative = read_env(env_path)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise InputError(f"--out {out}: {e.strerror}")

    import filly

    try:
        with captured_stdout() as log:
            renderer = filly.Renderer()
    except filly.FillyError as e:
        print("\n".join(log), file=sys.stderr)
        print(f"{PROG}: error: no OpenGL 4.1 context for Filament ({e}); it needs Debian's libegl1, "
              "libegl-mesa0 and libgl1-mesa-dri (Mesa's llvmpipe through EGL)", file=sys.stderr)
        return 1
    gl = next((l for l in log if "Mesa" in l or "OpenGL" in l or "llvmpipe" in l), "")
    with renderer:
        scene = renderer.create_scene()
        t0 = time.perf_counter()
        try:
            scene.load(str(scene_path))
        except filly.AssetError as e:
            raise InputError(f"{scene_path}: filly could not load it ({e})")
        load_ms = 1000 * (time.perf_counter() - t0)
        t0 = time.perf_counter()
        # Penumbra's column i + W/2 is Filament's column i: the 180 degree turn about +y.
        scene.environment = renderer.create_environment(np.ascontiguousarray(np.roll(env, env.shape[1] // 2, axis=1)))
        env_ms = 1000 * (time.perf_counter() - t0)
        scene.environment_visible = True
        scene.environment_intensity = a.env_intensity
        scene.environment_rotation_deg = a.env_rotation
        scene.tone_mapping = a.tonemap
        scene.encoding = "srgb"
        scene.antialiasing = "none"
        scene.msaa = 1
        scene.ssao = False
        scene.shadows = False
        scene.dithering = False
        scene.bloom = False

        cam = renderer.create_camera()
        cam.set_perspective(fov_y_deg=math.degrees(camera["yfov"]), aspect=camera["aspect"], near=camera["znear"],
                            far=camera["zfar"])
        cam.position = camera["position"]
        cam.look_at(camera["target"], camera["up"])
        cam.exposure = math.log2(1.0 / 1.2)  # Filament's exposure 1 / (1.2 2^EV100) = 1
        scene.camera = cam
        target = renderer.create_render_target(width=a.width, height=a.height)

        t0 = time.perf_counter()
        renderer.render(scene, target)
        image = target.read()
        first_ms = 1000 * (time.perf_counter() - t0)
        frames = []
        for _ in range(a.frames):
            t0 = time.perf_counter()
            renderer.render(scene, target)
            image = target.read()
            frames.append(1000 * (time.perf_counter() - t0))

    rgb = np.ascontiguousarray(image[..., :3])
    write_png(out / "filament.png", rgb)
    if float(rgb.max()) == 0.0:
        print(f"{PROG}: warning: the image is black", file=sys.stderr)
    report = {
        "renderer": "Filament (filly)",
        "filly_version": filly.__version__,
        "filament_version": "built into filly 0.2.1's wheel (release not stated)",
        "gl": gl.strip(),
        "scene": str(scene_path.resolve()),
        "environment": str(env_path.resolve()),
        "environment_format": env_format,
        "environment_size": [env.shape[1], env.shape[0]],
        "environment_texels_zeroed": {"non_finite": non_finite, "negative": negative},
        "environment_intensity": a.env_intensity,
        "environment_rotation_degrees": a.env_rotation,
        "width": a.width,
        "height": a.height,
        "tone_mapping": a.tonemap,
        "penumbra_tonemap": TONEMAPS[a.tonemap],
        "exposure": "radiance x 1 (camera EV100 log2(1/1.2)), times the environment intensity",
        "camera": camera,
        "frames": a.frames,
        "median_ms": float(np.median(frames)),
        "min_ms": float(np.min(frames)),
        "frame_ms": frames,
        "first_frame_ms": first_ms,
        "load_ms": load_ms,
        "environment_ms": env_ms,
        "timing": ("wall clock of renderer.render() + RenderTarget.read() per frame (submission, Filament's "
                   "passes and the readback of the 8-bit image into NumPy), frames after the first"),
        "image": "filament.png",
        "machine": {"cpus": os.cpu_count(), "load_average": list(os.getloadavg())},
    }
    (out / "filament.json").write_text(json.dumps(report, indent=2) + "\n")
    print(f"{PROG}: Filament (filly {filly.__version__}) on {gl.strip() or 'OpenGL'}")
    print(f"  {scene_path} under {env_path} (intensity {a.env_intensity:g}, rotation {a.env_rotation:g} degrees), "
          f"{a.width}x{a.height}, camera: {camera['source']}, tone mapping {a.tonemap}")
    print(f"  first frame {first_ms:.1f} ms; {a.frames} frames after it: median {report['median_ms']:.1f} ms, "
          f"fastest {report['min_ms']:.1f} ms (render + readback)")
    print(f"  load {load_ms:.0f} ms, environment filtering {env_ms:.0f} ms; "
          f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print(f"  wrote {out / 'filament.png'} and {out / 'filament.json'}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        sys.exit(2)
