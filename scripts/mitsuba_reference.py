#!/usr/bin/env python3
"""Independent Mitsuba 3 references for Penumbra's accuracy benchmark.

Run it through scripts/mitsuba-reference.sh, which provides build/mitsuba-venv (mitsuba
3.9.1 and numpy). Modes:

  (default)            for each scene of tests/data/accuracy/: Mitsuba's converged reference,
                       a sampler trial, an spp sweep; DIR/<scene>/mitsuba.json, the EXRs and a
                       table (spp, seconds, relMSE, interpolated time to 1e-2 and 1e-3)
  --write-scenes       (re)write tests/data/accuracy/*.gltf + .bin from the SCENES table
  --penumbra-check     render the scenes with penumbra-render at --penumbra-spp (two seeds)
                       and print the relMSE against Mitsuba's reference.exr in DIR
  --check-conventions  the convention checks: lat-long orientation and rotation
                       (OrientationLatLong.exr seen along the six axes), depth counting,
                       mirroring, field of view and thin lens, depth counting and sidedness
                       of an area light, each Penumbra vs Mitsuba
  --check-samplers     each Mitsuba sampler's converged mean against the independent
                       sampler's (ldsampler is biased here, so the reference never uses it)

The scenes use only materials both renderers define identically (see
tests/data/accuracy/README.md): Lambert (glTF metallic 0 with KHR_materials_specular
specularFactor 0) -> Mitsuba `diffuse`; a GGX conductor with F0 = 1 (base colour 1, metallic
1, roughness r) -> `roughconductor`, material "none", ggx, alpha = r^2, visible-normal
sampling, separable Smith G as Penumbra's default `--brdf ggx`. An emitter (a lamp) is a
black Lambert with glTF emissiveFactor x KHR_materials_emissive_strength -> the same
`diffuse` with an `area` emitter of that radiance.

Conventions mapped here (verified by --check-conventions):
  * depth: Penumbra's --max-depth counts surface interactions, an emitter hit among them but
    not an escape to the environment; Mitsuba's max_depth counts path segments. So Mitsuba
    max_depth = Penumbra max depth + 1 in an environment-lit scene, = Penumbra's in a scene lit
    by emitters alone (a scene with both has no single mapping and is refused);
  * roulette: where a scene sets roulette_depth R, Penumbra's --roulette-depth R and Mitsuba's
    rr_depth R are the same rule (survival min(max throughput, 0.95) after interaction R on);
  * emitters: Penumbra's shine from both sides (whatever glTF's doubleSided), Mitsuba's area
    emitters from the front only, so each emitting mesh gets a back-facing copy 0.01 mm behind
    it with the same radiance;
  * camera: Penumbra looks along the node's -z with its +y up and aspect = width / height;
    Mitsuba's look_at(origin, origin + forward, up), fov_axis "y", box filter (Penumbra
    jitters uniformly in the pixel);
  * thin lens: both put the focal plane at focus_distance along the view axis and sample the
    aperture disc uniformly (Mitsuba `thinlens`);
  * lat-long maps: Penumbra puts texel column i's centre at s = (i + 0.5) / W with s = 0.5
    toward -z, row j's at t = (j + 0.5) / H (clamped at the poles). Mitsuba's envmap puts
    column i at u = (i + 0.5) / W with u = 0 toward -z, but row j at v = j / (H - 1). So
    Mitsuba gets to_world = rotate_y(180 + rotation_degrees) and a resampled map of 2H + 1
    rows at v = l / 2H, taken from Penumbra's bilinear lookup: Mitsuba's bilinear
    interpolation of it is then exactly Penumbra's function of direction.
"""

from __future__ import annotations

import argparse
import base64
import json
import math
import subprocess
import sys
import time
from pathlib import Path

PROG = "mitsuba_reference.py"
REPO = Path(__file__).resolve().parent.parent
SCENE_DIR = REPO / "tests" / "data" / "accuracy"
DEFAULT_PENUMBRA = REPO / "build" / "release" / "samples" / "render" / "penumbra-render"
MITSUBA_VERSION = "3.9.1"
VARIANT = "scalar_rgb"
REL_MSE_EPSILON = 1e-2  # Penumbra's relMSE: mean of (t - r)^2 / (r^2 + epsilon)
TARGETS = (1e-2, 1e-3)
SAMPLERS = ("independent", "stratified", "multijitter", "ldsampler", "orthogonal")
# Samplers the reference may use. Mitsuba 3.9.1's ldsampler is biased on these scenes: in the
# furnace scene its mean is 0.8% above every other sampler's (and Penumbra's) on the Lambert
# sphere from depth 2 on, where light comes off the ground (--check-samplers measures it), so
# it is timed in the trial but never chosen.
UNBIASED_SAMPLERS = ("independent", "stratified", "multijitter", "orthogonal")
SWEEP_SEEDS = (0, 1, 2)
REFERENCE_SEED = 1000003  # and the next ones, one per part of the reference
TRIAL_SEEDS = (500001, 500002, 500003, 500004)
TIMING_NOTE = ("seconds: wall-clock time of each mi.render call alone (scene loading, sampler "
               "setup and EXR writing excluded), variant scalar_rgb on all threads")


def die(message: str) -> None:
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(1)


try:
    import numpy as np
except ImportError:
    die("numpy is not installed: run scripts/mitsuba-reference.sh, which makes build/mitsuba-venv")


# --------------------------------------------------------------------------------------------
# The scenes. Geometry, materials and the camera go into the glTF; the render settings both
# renderers need (size, depth, environment, lens) into scenes[0].extras.penumbra_accuracy.

def lambert(name, rgb):
    return {"name": name, "kind": "lambert", "color": list(rgb)}


def ggx_conductor(name, roughness):
    return {"name": name, "kind": "ggx_conductor", "roughness": roughness}


def lamp(name, radiance):
    """An emitter: black Lambert (it reflects nothing) of emitted radiance `radiance` (linear
    RGB): glTF emissiveFactor radiance / s with KHR_materials_emissive_strength s, the largest
    component (factor and strength exact for these values)."""
    return {"name": name, "kind": "lambert", "color": [0.0, 0.0, 0.0], "emission": list(radiance)}


def room_walls(lo, hi, materials):
    """The six walls of the box lo..hi as quads facing inward (corners counter-clockwise seen
    from inside); materials: floor, ceiling, back (-z), front (+z), left (-x), right (+x)."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    corners = {
        "floor": [[x0, y0, z0], [x0, y0, z1], [x1, y0, z1], [x1, y0, z0]],
        "ceiling": [[x0, y1, z0], [x1, y1, z0], [x1, y1, z1], [x0, y1, z1]],
        "back": [[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0]],
        "front": [[x0, y0, z1], [x0, y1, z1], [x1, y1, z1], [x1, y0, z1]],
        "left": [[x0, y0, z0], [x0, y1, z0], [x0, y1, z1], [x0, y0, z1]],
        "right": [[x1, y0, z0], [x1, y0, z1], [x1, y1, z1], [x1, y1, z0]],
    }
    return [{"name": f"wall_{w}", "corners": c, "material": materials[w]} for w, c in corners.items()]


def ceiling_lamp(center, half_x, half_z, material):
    """A horizontal quad at center facing down (-y)."""
    x, y, z = center
    return {"name": "lamp", "corners": [[x - half_x, y, z - half_z], [x + half_x, y, z - half_z],
                                        [x + half_x, y, z + half_z], [x - half_x, y, z + half_z]],
            "material": material}


STAGE_ENV = "tests/data/env/StageEnvLatLong.exr"  # relative to the repo root
ORIENTATION_ENV = "tests/data/env/OrientationLatLong.exr"

SCENES = {
    "furnace_spheres": {
        "description": "Lambert ground (albedo 0.5) and three spheres (orange Lambert, GGX "
                       "conductors F0 = 1 at roughness 0.5 and 0.2) under a uniform "
                       "environment of radiance 1, pinhole camera.",
        "settings": {
            "width": 128, "height": 128, "max_depth": 4,
            "environment": {"kind": "uniform", "color": [1.0, 1.0, 1.0]},
            "aperture_radius": 0.0, "focus_distance": 4.0,
        },
        "camera": {"position": [0.0, 1.45, 4.3], "target": [0.0, 0.45, 0.0], "yfov_degrees": 38.0},
        "materials": [lambert("ground_grey", [0.5, 0.5, 0.5]), lambert("orange", [0.8, 0.35, 0.1]),
                      ggx_conductor("metal_r05", 0.5), ggx_conductor("metal_r02", 0.2)],
        "ground": {"half_size": 25.0, "material": "ground_grey"},
        "spheres": [
            {"center": [-1.15, 0.5, 0.1], "radius": 0.5, "material": "orange"},
            {"center": [0.0, 0.5, -0.45], "radius": 0.5, "material": "metal_r05"},
            {"center": [1.15, 0.5, 0.1], "radius": 0.5, "material": "metal_r02"},
        ],
        # Mitsuba's run on a 2-core machine: spp of the converged reference, sweep cap.
        "reference_spp": 16384, "sweep_max_spp": 4096,
    },
    "demo_like": {
        "description": "The demo-like scene: Lambert ground (albedo 0.5), four spheres (red and "
                       "teal Lambert, GGX conductors F0 = 1 at roughness 0.3 and 0.5) lit by "
                       "StageEnvLatLong.exr turned 210 degrees at intensity 0.5, thin lens focused "
                       "on the middle sphere.",
        # 96 x 96: the reference's noise is what limits the benchmark here (about 2.7 / spp in
        # relMSE, the ground's environment light), and 16k spp at 128 x 128 took 7 minutes on
        # the 2-core machine. Roughness 0.3 rather than 0.2 for the polished sphere, whose
        # glossy caustics of the map's small bright light (radiance 4096) were fireflies that
        # made a third of the relMSE; the 210-degree turn tests the rotation in both renderers.
        "settings": {
            "width": 96, "height": 96, "max_depth": 4,
            "environment": {"kind": "latlong", "file": STAGE_ENV, "rotation_degrees": 210.0, "intensity": 0.5},
            "aperture_radius": 0.2, "focus_distance": None,  # None: the view-axis distance to the focus target
        },
        "camera": {"position": [0.35, 1.15, 4.6], "target": [0.0, 0.55, -0.3], "yfov_degrees": 40.0,
                   "focus_target": [0.0, 0.6, -0.3]},
        "materials": [lambert("ground_grey", [0.5, 0.5, 0.5]), lambert("red", [0.75, 0.12, 0.08]),
                      lambert("teal", [0.1, 0.45, 0.6]), ggx_conductor("metal_r03", 0.3),
                      ggx_conductor("metal_r05", 0.5)],
        "ground": {"half_size": 25.0, "material": "ground_grey"},
        "spheres": [
            {"center": [-1.35, 0.5, 0.7], "radius": 0.5, "material": "red"},
            {"center": [0.0, 0.6, -0.3], "radius": 0.6, "material": "metal_r03"},
            {"center": [1.35, 0.5, 0.6], "radius": 0.5, "material": "metal_r05"},
            {"center": [0.7, 0.35, -1.9], "radius": 0.35, "material": "teal"},
        ],
        "reference_spp": 16384, "sweep_max_spp": 4096,
    },
    "cornell_box": {
        "description": "A closed Cornell-style room (2 x 2 x 2 m, six Lambert walls: red left, green "
                       "right, the others white) lit only by a 0.5 x 0.5 m lamp 2 cm below the ceiling "
                       "facing down (radiance 16, 12, 8), with a pale blue Lambert sphere and a GGX "
                       "conductor F0 = 1 at roughness 0.3; no environment, camera inside, pinhole.",
        # Closed, so no path escapes: every path runs until max depth or roulette, the scene that
        # shows the per-bounce cost. Roulette from interaction 5 in both renderers (Mitsuba's
        # default rr_depth, the same rule as Penumbra's --roulette-depth 5).
        "settings": {
            "width": 128, "height": 128, "max_depth": 16, "roulette_depth": 5,
            "environment": {"kind": "none"},
            "aperture_radius": 0.0, "focus_distance": 1.97,
        },
        "camera": {"position": [0.0, 1.0, 0.97], "target": [0.0, 0.8, -1.0], "yfov_degrees": 68.0},
        "materials": [lambert("white", [0.725, 0.71, 0.68]), lambert("red", [0.63, 0.065, 0.05]),
                      lambert("green", [0.14, 0.45, 0.091]), lambert("pale_blue", [0.25, 0.45, 0.75]),
                      ggx_conductor("metal_r03", 0.3), lamp("lamp", [16.0, 12.0, 8.0])],
        "quads": room_walls([-1.0, 0.0, -1.0], [1.0, 2.0, 1.0],
                            {"floor": "white", "ceiling": "white", "back": "white", "front": "white",
                             "left": "red", "right": "green"})
                 + [ceiling_lamp([0.0, 1.98, 0.0], 0.25, 0.25, "lamp")],
        "spheres": [
            {"center": [-0.45, 0.4, -0.5], "radius": 0.4, "material": "pale_blue"},
            {"center": [0.45, 0.33, -0.45], "radius": 0.33, "material": "metal_r03"},
        ],
        "reference_spp": 4096, "sweep_max_spp": 512,
    },
}

QUICK = {"size": 32, "reference_spp": 64, "sweep_max_spp": 16, "trial_spp": 4, "seeds": 2}
TRIAL_SPP = 32
SPHERE_SEGMENTS, SPHERE_RINGS = 128, 64


def uv_sphere(segments=SPHERE_SEGMENTS, rings=SPHERE_RINGS):
    """Unit UV sphere: positions = normals (exact per vertex), counter-clockwise outward."""
    j = np.arange(rings + 1)[:, None]
    i = np.arange(segments + 1)[None, :]
    polar = math.pi * j / rings
    azimuth = 2.0 * math.pi * i / segments
    p = np.stack(np.broadcast_arrays(np.sin(polar) * np.sin(azimuth), np.cos(polar),
                                     np.sin(polar) * np.cos(azimuth)), axis=-1).reshape(-1, 3)
    p[np.abs(p) < 1e-15] = 0.0
    v = lambda jj, ii: jj * (segments + 1) + ii
    tris = []
    for jj in range(rings):
        for ii in range(segments):
            a, b, c, d = v(jj, ii), v(jj, ii + 1), v(jj + 1, ii), v(jj + 1, ii + 1)
            if jj > 0:
                tris.append((a, c, b))
            if jj < rings - 1:
                tris.append((b, c, d))
    idx = np.array(tris, dtype=np.uint32)
    # Check the winding: every triangle's geometric normal points outward.
    q = p[idx]
    cr = np.cross(q[:, 1] - q[:, 0], q[:, 2] - q[:, 0])
    assert np.all(np.einsum("ij,ij->i", cr, q.mean(axis=1)) > 0), "sphere winding"
    return p.astype(np.float32), p.astype(np.float32), idx


def ground_quad(half):
    p = np.array([[-half, 0, -half], [-half, 0, half], [half, 0, half], [half, 0, -half]], np.float32)
    n = np.tile(np.array([[0, 1, 0]], np.float32), (4, 1))
    return p, n, np.array([[0, 1, 2], [0, 2, 3]], np.uint32)


def quad(corners):
    """A planar quad from four corners counter-clockwise seen from the front: two triangles,
    the normal of their winding at every corner."""
    p = np.array(corners, np.float32)
    n = np.cross(p[1] - p[0], p[2] - p[0]).astype(np.float64)
    n /= np.linalg.norm(n)
    assert abs(float(np.dot(p[3] - p[0], n))) < 1e-6, "quad not planar"
    idx = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)
    for t in idx:  # both triangles wound the same way
        assert np.dot(np.cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]), n) > 0, "quad winding"
    return p, np.tile(n.astype(np.float32), (4, 1)), idx


def look_at_quaternion(position, target):
    """glTF node rotation (x, y, z, w) whose -z looks from position to target, +y up."""
    f = np.asarray(target, float) - np.asarray(position, float)
    f /= np.linalg.norm(f)
    r = np.cross(f, [0.0, 1.0, 0.0])
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    m = np.stack([r, u, -f], axis=1)  # columns: the camera's x, y, z in world space
    w = math.sqrt(max(0.0, 1.0 + m[0, 0] + m[1, 1] + m[2, 2])) / 2.0
    x = math.copysign(math.sqrt(max(0.0, 1.0 + m[0, 0] - m[1, 1] - m[2, 2])) / 2.0, m[2, 1] - m[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - m[0, 0] + m[1, 1] - m[2, 2])) / 2.0, m[0, 2] - m[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - m[0, 0] - m[1, 1] + m[2, 2])) / 2.0, m[1, 0] - m[0, 1])
    q = np.array([x, y, z, w])
    return (q / np.linalg.norm(q)).tolist()


class GltfBuilder:
    """A small glTF 2.0 writer: one .bin buffer, float32 VEC3 and uint32 index accessors."""

    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": "scripts/mitsuba_reference.py --write-scenes"},
                    "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [], "materials": [],
                    "cameras": [], "accessors": [], "bufferViews": [], "buffers": []}
        self.blob = bytearray()

    def _view(self, data: bytes, target: int) -> int:
        while len(self.blob) % 4:
            self.blob.append(0)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data),
                                        "target": target})
        self.blob += data
        return len(self.doc["bufferViews"]) - 1

    def vec3(self, a, with_bounds=False) -> int:
        a = np.ascontiguousarray(a, dtype="<f4")
        acc = {"bufferView": self._view(a.tobytes(), 34962), "componentType": 5126, "count": len(a), "type": "VEC3"}
        if with_bounds:
            acc["min"] = [float(x) for x in a.min(axis=0)]
            acc["max"] = [float(x) for x in a.max(axis=0)]
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def indices(self, idx) -> int:
        a = np.ascontiguousarray(idx, dtype="<u4").reshape(-1)
        self.doc["accessors"].append({"bufferView": self._view(a.tobytes(), 34963), "componentType": 5125,
                                      "count": len(a), "type": "SCALAR"})
        return len(self.doc["accessors"]) - 1

    def material(self, m) -> int:
        if m["kind"] == "lambert":
            g = {"name": m["name"],
                 "pbrMetallicRoughness": {"baseColorFactor": m["color"] + [1.0], "metallicFactor": 0.0,
                                          "roughnessFactor": 1.0},
                 "extensions": {"KHR_materials_specular": {"specularFactor": 0.0}}}
            self.doc.setdefault("extensionsUsed", [])
            if "KHR_materials_specular" not in self.doc["extensionsUsed"]:
                self.doc["extensionsUsed"].append("KHR_materials_specular")
        else:
            g = {"name": m["name"],
                 "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 1.0,
                                          "roughnessFactor": m["roughness"]}}
        if "emission" in m:
            strength = max(1.0, max(m["emission"]))
            g["emissiveFactor"] = [c / strength for c in m["emission"]]
            if strength != 1.0:
                g.setdefault("extensions", {})["KHR_materials_emissive_strength"] = {"emissiveStrength": strength}
                self.doc.setdefault("extensionsUsed", [])
                if "KHR_materials_emissive_strength" not in self.doc["extensionsUsed"]:
                    self.doc["extensionsUsed"].append("KHR_materials_emissive_strength")
        self.doc["materials"].append(g)
        return len(self.doc["materials"]) - 1

    def node(self, n: dict, root=True) -> int:
        self.doc["nodes"].append(n)
        k = len(self.doc["nodes"]) - 1
        if root:
            self.doc["scenes"][0]["nodes"].append(k)
        return k

    def camera(self, name, position, target, yfov, aspect, root=True):
        self.doc["cameras"].append({"name": name, "type": "perspective",
                                    "perspective": {"yfov": yfov, "aspectRatio": aspect, "znear": 0.01,
                                                    "zfar": 1000.0}})
        return self.node({"name": name, "camera": len(self.doc["cameras"]) - 1,
                          "translation": [float(x) for x in position],
                          "rotation": look_at_quaternion(position, target)}, root)

    def save(self, gltf_path: Path):
        bin_path = gltf_path.with_suffix(".bin")
        self.doc["buffers"] = [{"uri": bin_path.name, "byteLength": len(self.blob)}]
        for key in ("meshes", "materials", "cameras"):
            if not self.doc[key]:
                del self.doc[key]
        gltf_path.parent.mkdir(parents=True, exist_ok=True)
        bin_path.write_bytes(bytes(self.blob))
        gltf_path.write_text(json.dumps(self.doc, indent=1) + "\n")


def focus_distance_of(spec) -> float:
    s = spec["settings"]
    if s["focus_distance"] is not None:
        return float(s["focus_distance"])
    cam = spec["camera"]
    pos = np.asarray(cam["position"], float)
    f = np.asarray(cam["target"], float) - pos
    f /= np.linalg.norm(f)
    return round(float(np.dot(np.asarray(cam["focus_target"], float) - pos, f)), 4)


def write_scene(name: str, spec: dict, folder: Path) -> Path:
    b = GltfBuilder()
    mats = {m["name"]: b.material(m) for m in spec["materials"]}
    sp, sn, si = uv_sphere()
    sphere_acc = (b.vec3(sp, True), b.vec3(sn), b.indices(si))
    if "ground" in spec:
        gp, gn, gi = ground_quad(spec["ground"]["half_size"])
        ground_acc = (b.vec3(gp, True), b.vec3(gn), b.indices(gi))
    quad_acc = []
    for q in spec.get("quads", []):
        qp, qn, qi = quad(q["corners"])
        quad_acc.append((b.vec3(qp, True), b.vec3(qn), b.indices(qi)))

    def mesh(mname, acc, material):
        b.doc["meshes"].append({"name": mname, "primitives": [
            {"attributes": {"POSITION": acc[0], "NORMAL": acc[1]}, "indices": acc[2], "material": mats[material]}]})
        return len(b.doc["meshes"]) - 1

    s = spec["settings"]
    cam = spec["camera"]
    b.camera("camera", cam["position"], cam["target"], math.radians(cam["yfov_degrees"]), s["width"] / s["height"])
    if "ground" in spec:
        b.node({"name": "ground", "mesh": mesh("ground", ground_acc, spec["ground"]["material"])})
    for q, acc in zip(spec.get("quads", []), quad_acc):
        b.node({"name": q["name"], "mesh": mesh(q["name"], acc, q["material"])})
    for k, sph in enumerate(spec["spheres"]):
        r = float(sph["radius"])
        b.node({"name": f"sphere{k}_{sph['material']}", "mesh": mesh(f"sphere{k}", sphere_acc, sph["material"]),
                "translation": [float(x) for x in sph["center"]], "scale": [r, r, r]})
    settings = dict(s)
    settings["focus_distance"] = focus_distance_of(spec)
    settings.update({"normal_strategy": "none", "brdf": "ggx"})
    b.doc["scenes"][0]["name"] = name
    b.doc["scenes"][0]["extras"] = {"penumbra_accuracy": settings, "description": spec["description"]}
    path = folder / f"{name}.gltf"
    b.save(path)
    return path


# --------------------------------------------------------------------------------------------
# Reading the glTF back (just what the scenes above use, and refusing anything else).

def _quat_matrix(q):
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _local_matrix(node):
    if "matrix" in node:
        return np.array(node["matrix"], float).reshape(4, 4).T  # glTF: column-major
    m = np.eye(4)
    t = np.array(node.get("translation", [0, 0, 0]), float)
    r = _quat_matrix(node.get("rotation", [0, 0, 0, 1]))
    s = np.array(node.get("scale", [1, 1, 1]), float)
    m[:3, :3] = r * s[None, :]
    m[:3, 3] = t
    return m


def read_gltf(path: Path, camera_index: int = 0) -> dict:
    if not path.is_file():
        die(f"scene file {path} not found (scripts/mitsuba-reference.sh --write-scenes makes it)")
    try:
        doc = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        die(f"{path}: not a readable .gltf ({e})")
    buffers = []
    for buf in doc.get("buffers", []):
        uri = buf.get("uri", "")
        if uri.startswith("data:"):
            buffers.append(base64.b64decode(uri.split(",", 1)[1]))
        else:
            f = path.parent / uri
            if not f.is_file():
                die(f"{path}: buffer {f} not found")
            buffers.append(f.read_bytes())

    def accessor(k):
        a = doc["accessors"][k]
        view = doc["bufferViews"][a["bufferView"]]
        dtype = {5126: "<f4", 5125: "<u4", 5123: "<u2", 5121: "u1"}[a["componentType"]]
        n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[a["type"]]
        item = np.dtype(dtype).itemsize * n
        stride = view.get("byteStride", item)
        start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        raw = buffers[view["buffer"]]
        rows = [np.frombuffer(raw, dtype, n, start + r * stride) for r in range(a["count"])] if stride != item \
            else [np.frombuffer(raw, dtype, n * a["count"], start).reshape(-1, n)]
        return np.vstack(rows) if stride != item else rows[0]

    def material(k):
        m = doc["materials"][k]
        name = m.get("name", f"material {k}")
        pbr = m.get("pbrMetallicRoughness", {})
        if any(key in m for key in ("normalTexture", "occlusionTexture", "emissiveTexture")) or \
                any(key in pbr for key in ("baseColorTexture", "metallicRoughnessTexture")):
            die(f"{path}: material '{name}' has textures; the benchmark's materials have none")
        base = [float(x) for x in pbr.get("baseColorFactor", [1, 1, 1, 1])]
        metallic = float(pbr.get("metallicFactor", 1.0))
        roughness = float(pbr.get("roughnessFactor", 1.0))
        spec = m.get("extensions", {}).get("KHR_materials_specular")
        # Emission: emissiveFactor x KHR_materials_emissive_strength, as Penumbra's loader reads it.
        strength = float(m.get("extensions", {}).get("KHR_materials_emissive_strength", {})
                         .get("emissiveStrength", 1.0))
        emission = [float(c) * strength for c in m.get("emissiveFactor", [0, 0, 0])]
        extra = {"emission": emission, "double_sided": bool(m.get("doubleSided", False))} \
            if any(c != 0 for c in emission) else {}
        if metallic == 0.0 and spec is not None and float(spec.get("specularFactor", 1.0)) == 0.0 \
                and "specularTexture" not in spec:
            return {"name": name, "kind": "lambert", "color": base[:3], **extra}
        if metallic == 1.0 and base[:3] == [1.0, 1.0, 1.0]:
            return {"name": name, "kind": "ggx_conductor", "roughness": roughness, **extra}
        die(f"{path}: material '{name}' is neither Lambert (metallic 0, KHR_materials_specular "
            "specularFactor 0) nor a white GGX conductor (base colour 1, metallic 1)")

    meshes, cameras = [], []

    def walk(k, parent):
        node = doc["nodes"][k]
        world = parent @ _local_matrix(node)
        if "camera" in node:
            cam = doc["cameras"][node["camera"]]
            if cam.get("type") != "perspective":
                die(f"{path}: camera {node['camera']} is not perspective")
            pos = world[:3, 3]
            fwd = world[:3, :3] @ np.array([0, 0, -1.0])
            up = world[:3, :3] @ np.array([0, 1.0, 0])
            cameras.append({"position": pos, "forward": fwd / np.linalg.norm(fwd), "up": up / np.linalg.norm(up),
                            "yfov": float(cam["perspective"]["yfov"])})
        if "mesh" in node:
            lin = world[:3, :3]
            normal_matrix = np.linalg.inv(lin).T
            for p_i, prim in enumerate(doc["meshes"][node["mesh"]]["primitives"]):
                if prim.get("mode", 4) != 4:
                    die(f"{path}: mesh {node['mesh']} has a primitive that is not triangles")
                attrs = prim["attributes"]
                if "NORMAL" not in attrs:
                    die(f"{path}: mesh {node['mesh']} has no per-vertex normals")
                p = accessor(attrs["POSITION"]).astype(np.float64)
                n = accessor(attrs["NORMAL"]).astype(np.float64)
                idx = accessor(prim["indices"]).astype(np.uint32).reshape(-1, 3) if "indices" in prim \
                    else np.arange(len(p), dtype=np.uint32).reshape(-1, 3)
                pw = p @ lin.T + world[:3, 3]
                nw = n @ normal_matrix.T
                nw /= np.linalg.norm(nw, axis=1, keepdims=True)
                if np.linalg.det(lin) < 0:
                    idx = idx[:, [0, 2, 1]]
                if "material" not in prim:
                    die(f"{path}: mesh {node['mesh']} has a primitive without a material")
                meshes.append({"name": f"{node.get('name', 'node' + str(k))}_{p_i}",
                               "positions": pw.astype(np.float32), "normals": nw.astype(np.float32),
                               "indices": np.ascontiguousarray(idx), "material": material(prim["material"])})
        for c in node.get("children", []):
            walk(c, world)

    scene = doc["scenes"][doc.get("scene", 0)]
    for k in scene["nodes"]:
        walk(k, np.eye(4))
    if not cameras:
        die(f"{path}: the scene has no camera")
    if camera_index >= len(cameras):
        die(f"{path}: no camera {camera_index}")
    settings = scene.get("extras", {}).get("penumbra_accuracy")
    return {"path": path, "meshes": meshes, "camera": cameras[camera_index], "settings": settings}


# --------------------------------------------------------------------------------------------
# Mitsuba.

def load_mitsuba():
    try:
        import drjit as dr
        import mitsuba as mi
    except ImportError as e:
        die(f"mitsuba is not installed ({e}); run scripts/mitsuba-reference.sh, which makes build/mitsuba-venv")
    if mi.__version__ != MITSUBA_VERSION:
        die(f"mitsuba {mi.__version__} found, {MITSUBA_VERSION} needed")
    mi.set_variant(VARIANT)
    mi.set_log_level(mi.LogLevel.Error)
    return mi, dr


def read_exr_rgb(mi, path: Path):
    if not Path(path).is_file():
        die(f"{path}: no such EXR")
    bmp = mi.Bitmap(str(path))
    a = np.array(bmp, dtype=np.float32)
    if a.ndim == 2:
        a = a[:, :, None]
    return np.repeat(a, 3, axis=2) if a.shape[2] == 1 else a[:, :, :3]


def write_exr(mi, path: Path, rgb):
    """Float RGBA (alpha 1), like penumbra-render's EXR output."""
    rgba = np.concatenate([rgb, np.ones(rgb.shape[:2] + (1,), np.float32)], axis=2).astype(np.float32)
    mi.Bitmap(np.ascontiguousarray(rgba), pixel_format=mi.Bitmap.PixelFormat.RGBA).write(str(path))


def penumbra_latlong_for_mitsuba(texels):
    """The map Mitsuba's envmap needs to show Penumbra's bilinear lat-long function.

    Penumbra: row j's centre at t = (j + 0.5) / H, clamped to the edge rows toward the poles.
    Mitsuba: row l of an H'-row map at v = l / (H' - 1). With H' = 2H + 1 rows at v = l / 2H
    (the row centres and the midpoints between them, and both poles) Mitsuba's linear
    interpolation reproduces Penumbra's piecewise-linear one exactly. Columns already agree
    (both at (i + 0.5) / W, wrapping), up to the 180-degree turn that to_world carries.
    """
    h = texels.shape[0]
    out = np.empty((2 * h + 1,) + texels.shape[1:], np.float32)
    out[1::2] = texels
    out[2:-1:2] = 0.5 * (texels[:-1].astype(np.float64) + texels[1:])
    out[0] = texels[0]
    out[-1] = texels[-1]
    return out


_ENV_CACHE = {}


def environment_dict(mi, env: dict, raw_latlong=False):
    if env["kind"] == "none":
        return None
    if env["kind"] == "uniform":
        scale = float(env.get("intensity", 1.0))
        return {"type": "constant", "radiance": {"type": "rgb", "value": [scale * c for c in env["color"]]}}
    if env["kind"] != "latlong":
        die(f"environment kind '{env['kind']}' is not supported")
    f = env_path(env)
    if (f, raw_latlong) not in _ENV_CACHE:
        texels = read_exr_rgb(mi, f)
        texels = np.where(np.isfinite(texels), texels, 0.0).astype(np.float32)  # as Penumbra's loader
        if not raw_latlong:  # raw: only for the convention check, to show what the resampling is for
            texels = penumbra_latlong_for_mitsuba(texels)
        _ENV_CACHE[(f, raw_latlong)] = mi.Bitmap(np.ascontiguousarray(texels), pixel_format=mi.Bitmap.PixelFormat.RGB)
    return {"type": "envmap", "bitmap": _ENV_CACHE[(f, raw_latlong)], "scale": float(env.get("intensity", 1.0)),
            "to_world": mi.ScalarTransform4f().rotate(axis=[0, 1, 0],
                                                      angle=180.0 + float(env.get("rotation_degrees", 0.0)))}


def env_path(env) -> Path:
    p = Path(env["file"])
    return p if p.is_absolute() else (REPO / p).resolve()


def bsdf_dict(m):
    if m["kind"] == "lambert":
        return {"type": "diffuse", "reflectance": {"type": "rgb", "value": m["color"]}}
    return {"type": "roughconductor", "material": "none", "distribution": "ggx",
            "alpha": float(m["roughness"]) ** 2, "sample_visible": True}


def has_emitters(scene) -> bool:
    return any("emission" in m["material"] for m in scene["meshes"])


def mitsuba_max_depth(scene, settings) -> int:
    """Mitsuba's max_depth for Penumbra's max depth P. Mitsuba counts a path's segments, for
    emitters and the environment alike; Penumbra counts its surface interactions, an emitter
    hit among them but not an escape to the environment. So an environment-lit path of P
    interactions has P + 1 segments, an emitter-lit one P: Mitsuba max_depth P + 1 with an
    environment, P with emitters (and no single value for a scene with both)."""
    p = int(settings["max_depth"])
    environment = settings["environment"]["kind"] != "none"
    if environment and has_emitters(scene):
        die(f"{scene['path']}: an environment and emitters together have no one Mitsuba max_depth "
            "(Mitsuba counts segments, Penumbra interactions without the escape)")
    return p + 1 if environment else p


# Penumbra's emitters shine from both sides today (a hit on either side counts their emission,
# and so do light samples), whatever the glTF's doubleSided; Mitsuba's area emitters shine from
# the front only. So each emitting mesh gets a back-facing copy (winding and normals reversed)
# this far behind it, emitting the same radiance: a ray from either side meets the emitter
# facing it first. When single-sided glTF emitters shine from the front only in Penumbra, the
# copy should follow the material's doubleSided ("double_sided" in read_gltf's material).
EMITTERS_TWO_SIDED = True
# Small against the scenes' gaps: 0.1 mm thinned cornell_box's 2 cm between lamp and ceiling by
# 0.5%, which darkened the image by about 0.03% (the light through the gap is 6% of it). Large
# against float rounding: of rays cast at the lamp in Mitsuba, 1 in 40000 from below at grazing
# angles met a copy from its back (as with 0.1 mm: rounding at the quad's edge), 0 in 7000 from
# the ceiling.
EMITTER_BACK_OFFSET = 1e-5  # metres, along the reversed normal


def mitsuba_mesh(mi, name, positions, normals, indices, bsdf, emitter=None):
    props = mi.Properties()
    props["bsdf"] = bsdf
    if emitter is not None:
        props["emitter"] = emitter
    mesh = mi.Mesh(name, len(positions), len(indices), props=props, has_vertex_normals=True,
                   has_vertex_texcoords=False)
    params = mi.traverse(mesh)
    params["vertex_positions"] = type(params["vertex_positions"])(positions.ravel())
    params["vertex_normals"] = type(params["vertex_normals"])(normals.ravel())
    params["faces"] = type(params["faces"])(indices.ravel())
    params.update()
    return mesh


def mitsuba_scene(mi, scene, settings, sampler="independent", width=None, height=None, mitsuba_depth=None,
                  raw_latlong=False, two_sided_emitters=EMITTERS_TWO_SIDED):
    w = width or settings["width"]
    h = height or settings["height"]
    cam = scene["camera"]
    pos = cam["position"]
    sensor = {
        "type": "thinlens" if settings["aperture_radius"] > 0 else "perspective",
        "fov": math.degrees(cam["yfov"]), "fov_axis": "y",
        "to_world": mi.ScalarTransform4f().look_at(origin=pos.tolist(), target=(pos + cam["forward"]).tolist(),
                                                   up=cam["up"].tolist()),
        "film": {"type": "hdrfilm", "width": w, "height": h, "rfilter": {"type": "box"},
                 "pixel_format": "rgb", "component_format": "float32"},
        "sampler": {"type": sampler, "sample_count": 1},
    }
    if settings["aperture_radius"] > 0:
        sensor["aperture_radius"] = float(settings["aperture_radius"])
        sensor["focus_distance"] = float(settings["focus_distance"])
    integrator = {"type": "path", "max_depth": mitsuba_depth or mitsuba_max_depth(scene, settings),
                  "hide_emitters": False}
    if "roulette_depth" in settings:  # the same rule as Penumbra's, from the same interaction
        integrator["rr_depth"] = int(settings["roulette_depth"])
    d = {"type": "scene", "integrator": integrator, "sensor": sensor}
    env = environment_dict(mi, settings["environment"], raw_latlong)
    if env is not None:
        d["environment"] = env
    bsdfs = {}
    for k, m in enumerate(scene["meshes"]):
        key = json.dumps(m["material"], sort_keys=True)
        if key not in bsdfs:
            bsdfs[key] = mi.load_dict(bsdf_dict(m["material"]))
        emission = m["material"].get("emission")

        def area():
            return mi.load_dict({"type": "area", "radiance": {"type": "rgb", "value": emission}}) if emission else None
        d[f"mesh{k}"] = mitsuba_mesh(mi, m["name"], m["positions"], m["normals"], m["indices"], bsdfs[key], area())
        if emission and two_sided_emitters:
            d[f"mesh{k}_back"] = mitsuba_mesh(
                mi, m["name"] + "_back", (m["positions"] - EMITTER_BACK_OFFSET * m["normals"]).astype(np.float32),
                -m["normals"], np.ascontiguousarray(m["indices"][:, [0, 2, 1]]), bsdfs[key], area())
    return mi.load_dict(d)


def effective_spp(scene, spp):
    s = scene.sensors()[0].sampler()
    s.set_sample_count(spp)
    return int(s.sample_count())


def largest_spp_at_most(scene, spp):
    """The largest sample count the scene's sampler takes (it rounds) that is at most spp."""
    n = spp
    while n > 1 and effective_spp(scene, n) > spp:
        n //= 2
    return effective_spp(scene, n)


def render(mi, scene, spp, seed):
    t0 = time.perf_counter()
    img = mi.render(scene, spp=spp, seed=seed)
    seconds = time.perf_counter() - t0
    return np.array(img, dtype=np.float32)[:, :, :3], seconds


def rel_mse(test, ref) -> float:
    t = np.asarray(test, np.float64)[:, :, :3]
    r = np.asarray(ref, np.float64)[:, :, :3]
    if t.shape != r.shape:
        die(f"relMSE of images of different sizes {t.shape} and {r.shape}")
    return float(np.mean((t - r) ** 2 / (r * r + REL_MSE_EPSILON)))


def time_to(points, target):
    """Seconds to reach relMSE `target` by log-log interpolation between (seconds, relMSE)
    sweep points in spp order; (value, how): 'interpolated', 'extrapolated' (beyond the last
    two points) or 'before first point'."""
    pts = [(s, e) for s, e in points if s > 0 and e > 0]
    if len(pts) < 2:
        return None, "too few points"
    for (s0, e0), (s1, e1) in zip(pts, pts[1:]):
        if e0 >= target >= e1 and e0 != e1:
            f = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(s0) + f * (math.log(s1) - math.log(s0))), "interpolated"
    if pts[0][1] < target:
        return pts[0][0], "before first point"
    (s0, e0), (s1, e1) = pts[-2], pts[-1]
    if e1 >= e0:
        return None, "not converging"
    f = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
    return math.exp(math.log(s0) + f * (math.log(s1) - math.log(s0))), "extrapolated"


# --------------------------------------------------------------------------------------------
# The reference run.

def scene_names(arg: str):
    if arg == "all":
        return list(SCENES)
    if arg not in SCENES:
        die(f"unknown scene '{arg}' (known: {', '.join(SCENES)}, all)")
    return [arg]


def load_benchmark_scene(name):
    path = SCENE_DIR / f"{name}.gltf"
    scene = read_gltf(path)
    if not scene["settings"]:
        die(f"{path}: no scenes[0].extras.penumbra_accuracy (rewrite it with --write-scenes)")
    return scene


def json_environment(env):
    if env["kind"] == "none":
        return {"kind": "none"}
    if env["kind"] == "uniform":
        return {"kind": "uniform", "color": env["color"]}
    return {"kind": "latlong", "file": env["file"], "rotation_degrees": env.get("rotation_degrees", 0.0),
            "intensity": env.get("intensity", 1.0)}


def run_scene(mi, dr, name, out_root: Path, quick: bool, samplers):
    scene = load_benchmark_scene(name)
    settings = dict(scene["settings"])
    spec = SCENES[name]
    if quick:
        settings["width"] = settings["height"] = QUICK["size"]
    ref_spp = QUICK["reference_spp"] if quick else spec["reference_spp"]
    cap = QUICK["sweep_max_spp"] if quick else spec["sweep_max_spp"]
    trial_spp = QUICK["trial_spp"] if quick else TRIAL_SPP
    seeds = SWEEP_SEEDS[:QUICK["seeds"]] if quick else SWEEP_SEEDS
    out = out_root / name
    out.mkdir(parents=True, exist_ok=True)
    threads = int(dr.thread_count())
    mitsuba_depth = mitsuba_max_depth(scene, settings)
    print(f"== {name}: {settings['width']}x{settings['height']}, Penumbra max depth {settings['max_depth']} "
          f"(Mitsuba {mitsuba_depth}), {threads} threads", flush=True)

    # 1. Sampler trial: each sampler's relMSE at trial_spp from four seeds (the per-pixel
    #    variance over the seeds, over the pooled mean's r^2 + epsilon: no reference needed,
    #    all samplers are unbiased), times its median render time: the lower, the less time
    #    to a given relMSE.
    trial = {}
    images = {}
    for s in samplers:
        sc = mitsuba_scene(mi, scene, settings, s)
        n = effective_spp(sc, trial_spp)
        imgs, secs = [], []
        for seed in TRIAL_SEEDS:
            img, t = render(mi, sc, n, seed)
            imgs.append(img.astype(np.float64))
            secs.append(t)
        images[s] = np.stack(imgs)
        trial[s] = {"spp": n, "seconds": float(np.median(secs))}
    pooled = np.mean([images[s].mean(axis=0) for s in samplers], axis=0)
    for s in samplers:
        trial[s]["rel_mse"] = float(np.mean(images[s].var(axis=0, ddof=1) / (pooled ** 2 + REL_MSE_EPSILON)))
        trial[s]["merit"] = trial[s]["rel_mse"] * trial[s]["seconds"]
    eligible = [s for s in samplers if s in UNBIASED_SAMPLERS] or ["independent"]
    best = min(eligible, key=lambda s: trial[s]["merit"] if s in trial else math.inf)
    base = trial.get("independent", trial[samplers[0]])["merit"]
    print(f"  sampler trial ({trial_spp} spp asked, {len(TRIAL_SEEDS)} seeds; relMSE x seconds, lower is better):")
    for s in samplers:
        t = trial[s]
        print(f"    {s:12s} spp {t['spp']:4d}  {t['seconds']:7.3f} s  relMSE {t['rel_mse']:.4e}  "
              f"x time {t['merit']:.3e}  (efficiency {base / t['merit']:.2f}x independent's)"
              + ("" if s in UNBIASED_SAMPLERS else "  [biased in Mitsuba 3.9.1: not eligible]"))
    print(f"  -> {best}", flush=True)

    # 2. The converged reference: K renders of n spp with different seeds (n the largest count
    #    the sampler takes that is at most half the target, K = target / n), averaged; their
    #    spread gives the reference's own relMSE (the variance of their mean over r^2 + eps).
    sc = mitsuba_scene(mi, scene, settings, best)
    part_spp = largest_spp_at_most(sc, ref_spp // 2)
    parts = max(2, round(ref_spp / part_spp))
    renders, ref_seconds = [], 0.0
    for k in range(parts):
        img, t = render(mi, sc, part_spp, REFERENCE_SEED + k)
        renders.append(img.astype(np.float64))
        ref_seconds += t
        print(f"  reference part {k + 1}/{parts}: {part_spp} spp, seed {REFERENCE_SEED + k}: {t:.1f} s", flush=True)
    stack = np.stack(renders)
    reference = stack.mean(axis=0)
    ref_noise = float(np.mean(stack.var(axis=0, ddof=1) / parts / (reference ** 2 + REL_MSE_EPSILON)))
    write_exr(mi, out / "reference.exr", reference.astype(np.float32))
    print(f"  reference: {parts * part_spp} spp, {ref_seconds:.1f} s, its own relMSE (from the parts' spread) "
          f"{ref_noise:.2e}", flush=True)

    # 3. The sweep, doubling spp until the mean relMSE passes 1e-3 or the cap.
    sweep, rows = [], []
    counts = []
    n = 1
    while n <= cap:
        e = effective_spp(sc, n)
        if e <= cap and e not in counts:
            counts.append(e)
        n *= 2
    for n in counts:
        errs, secs = [], []
        for seed in seeds:
            img, t = render(mi, sc, n, seed)
            exr = f"spp{n}_seed{seed}.exr"
            write_exr(mi, out / exr, img)
            e = rel_mse(img, reference)
            sweep.append({"spp": n, "seed": seed, "seconds": round(t, 6), "exr": exr, "rel_mse": e})
            errs.append(e)
            secs.append(t)
        rows.append((n, float(np.mean(secs)), float(np.mean(errs)), float(np.std(errs))))
        print(f"  spp {n:5d}: {rows[-1][1]:8.3f} s  relMSE {rows[-1][2]:.4e} (+- {rows[-1][3]:.1e} over seeds)",
              flush=True)
        if rows[-1][2] < TARGETS[-1]:
            break

    doc = {
        "scene": str((SCENE_DIR / f"{name}.gltf").relative_to(REPO)),
        "width": settings["width"], "height": settings["height"], "max_depth": settings["max_depth"],
        "environment": json_environment(settings["environment"]),
        "aperture_radius": settings["aperture_radius"], "focus_distance": settings["focus_distance"],
        "normal_strategy": settings.get("normal_strategy", "none"), "brdf": settings.get("brdf", "ggx"),
        "mitsuba": {"version": mi.__version__, "variant": VARIANT, "threads": threads, "sampler": best,
                    "integrator": "path", "max_depth": mitsuba_depth, "timing": TIMING_NOTE},
        "reference": {"exr": "reference.exr", "spp": parts * part_spp, "seconds": round(ref_seconds, 3)},
        "sweep": sweep,
    }
    if "roulette_depth" in settings:  # penumbra-bench's --vs-mitsuba reads it (default: no roulette)
        doc["roulette_depth"] = doc["mitsuba"]["rr_depth"] = settings["roulette_depth"]
    (out / "mitsuba.json").write_text(json.dumps(doc, indent=1) + "\n")

    print(f"  {'spp':>6} {'seconds':>10} {'relMSE':>11}")
    for n, s, e, _ in rows:
        print(f"  {n:6d} {s:10.3f} {e:11.4e}")
    for target in TARGETS:
        t, how = time_to([(s, e) for _, s, e, _ in rows], target)
        print(f"  time to relMSE {target:g}: " + (f"{t:.3f} s ({how})" if t is not None else how))
    print(f"  wrote {out / 'mitsuba.json'}", flush=True)
    return doc


# --------------------------------------------------------------------------------------------
# Penumbra runs (the cross-check and the convention checks).

def penumbra_args(settings, scene_path, out_exr, spp, seed, width=None, height=None, max_depth=None, camera=0):
    env = settings["environment"]
    a = ["--scene", str(scene_path), "--quality", "reference", "--normal-strategy", settings.get("normal_strategy", "none"),
         "--brdf", settings.get("brdf", "ggx"), "--max-depth", str(max_depth or settings["max_depth"]),
         "--width", str(width or settings["width"]), "--height", str(height or settings["height"]),
         "--spp", str(spp), "--seed", str(seed), "--out", str(out_exr), "--stats", "--camera", str(camera)]
    if "roulette_depth" in settings:
        a += ["--roulette-depth", str(settings["roulette_depth"])]
    if env["kind"] == "none":
        a += ["--no-env"]
    elif env["kind"] == "uniform":
        a += ["--env-color", ",".join(f"{c:g}" for c in env["color"])]
        if env.get("intensity", 1.0) != 1.0:
            a += ["--env-intensity", f"{env['intensity']:g}"]
    else:
        a += ["--env", str(env_path(env)), "--env-rotation", f"{env.get('rotation_degrees', 0.0):g}",
              "--env-intensity", f"{env.get('intensity', 1.0):g}"]
    a += ["--aperture", f"{settings['aperture_radius']:g}"]
    if settings["aperture_radius"] > 0:
        a += ["--focus-distance", f"{settings['focus_distance']:g}"]
    return a


def run_penumbra(binary: Path, args):
    for attempt in range(10):  # the binary may be momentarily missing while it is rebuilt
        try:
            t0 = time.perf_counter()
            p = subprocess.run([str(binary)] + args, capture_output=True, text=True)
            seconds = time.perf_counter() - t0
            break
        except OSError as e:
            print(f"  cannot run {binary} ({e.strerror}; being rebuilt?): waiting 30 s", flush=True)
            time.sleep(30)
    else:
        die(f"{binary} cannot be run")
    if p.returncode != 0:
        die(f"penumbra-render failed ({p.returncode}): {(p.stderr or p.stdout).strip().splitlines()[-1:]}")
    stats = None
    try:
        stats = json.loads(p.stdout[p.stdout.index("{"):])
    except ValueError:
        pass
    return seconds, stats


def penumbra_check(mi, names, out_root: Path, binary: Path, spp: int):
    for name in names:
        scene = load_benchmark_scene(name)
        settings = scene["settings"]
        ref_path = out_root / name / "reference.exr"
        doc_path = out_root / name / "mitsuba.json"
        if not ref_path.is_file() or not doc_path.is_file():
            die(f"{ref_path} or mitsuba.json missing: run the reference first")
        doc = json.loads(doc_path.read_text())
        mref = read_exr_rgb(mi, ref_path)
        settings = dict(settings, width=doc["width"], height=doc["height"])
        work = out_root / name / "penumbra_check"
        work.mkdir(parents=True, exist_ok=True)
        imgs = []
        for seed in (11, 12):
            exr = work / f"penumbra_spp{spp}_seed{seed}.exr"
            secs, stats = run_penumbra(binary, penumbra_args(settings, scene["path"], exr, spp, seed))
            imgs.append(read_exr_rgb(mi, exr).astype(np.float64))
            print(f"  {name}: penumbra {spp} spp seed {seed}: {secs:.1f} s", flush=True)
        pen = 0.5 * (imgs[0] + imgs[1])
        write_exr(mi, work / f"penumbra_spp{2 * spp}.exr", pen.astype(np.float32))
        pen_noise = 0.25 * float(np.mean((imgs[0] - imgs[1]) ** 2 / (mref ** 2 + REL_MSE_EPSILON)))
        e = rel_mse(pen, mref)
        mean_ratio = pen.mean(axis=(0, 1)) / mref.mean(axis=(0, 1))
        print(f"  {name}: relMSE(Penumbra {2 * spp} spp, Mitsuba {doc['reference']['spp']} spp) = {e:.3e}; "
              f"Penumbra's own noise {pen_noise:.2e}; mean ratio P/M (rgb) "
              f"{' '.join(f'{x:.4f}' for x in mean_ratio)}", flush=True)
        err = (pen - mref) ** 2 / (mref ** 2 + REL_MSE_EPSILON)
        per_pixel = err.mean(axis=2)
        worst = np.dstack(np.unravel_index(np.argsort(per_pixel.ravel())[::-1][:5], per_pixel.shape))[0]
        print(f"    worst pixels (x, y: relMSE): " +
              ", ".join(f"({x}, {y}: {per_pixel[y, x]:.2e})" for y, x in worst))
        np.save(work / "per_pixel_rel_mse.npy", per_pixel)


# --------------------------------------------------------------------------------------------
# Convention checks.

def write_orientation_scene(path: Path):
    """Six cameras at the origin looking along +x, -x, +z, -z, +y, -y with a 30-degree field of
    view, which frames each face's label of OrientationLatLong.exr, and one tiny black
    triangle far below (Penumbra needs a mesh; no view sees it)."""
    b = GltfBuilder()
    looks = [("+x", [1, 0, 0]), ("-x", [-1, 0, 0]), ("+z", [0, 0, 1]), ("-z", [0, 0, -1]),
             ("+y", [0, 1, 0.0001]), ("-y", [0, -1, 0.0001])]
    for label, d in looks:
        b.camera(f"look{label}", [0, 0, 0], d, math.radians(30.0), 1.0)
    mat = b.material(lambert("black", [0.0, 0.0, 0.0]))
    p = np.array([[50, -1000, 50], [50.001, -1000, 50], [50, -1000, 50.001]], np.float32)
    n = np.tile(np.array([[0, 1.0, 0]], np.float32), (3, 1))
    acc = (b.vec3(p, True), b.vec3(n), b.indices(np.array([[0, 2, 1]], np.uint32)))
    b.doc["meshes"].append({"primitives": [{"attributes": {"POSITION": acc[0], "NORMAL": acc[1]},
                                            "indices": acc[2], "material": mat}]})
    b.node({"mesh": 0})
    b.save(path)
    return [label for label, _ in looks]


def write_png(mi, path: Path, rgb):
    a = np.clip(np.nan_to_num(rgb), 0.0, 1.0)
    a = np.where(a <= 0.0031308, 12.92 * a, 1.055 * np.power(a, 1 / 2.4) - 0.055)
    mi.Bitmap(np.ascontiguousarray((a * 255 + 0.5).astype(np.uint8)), pixel_format=mi.Bitmap.PixelFormat.RGB) \
        .write(str(path))


def check_conventions(mi, out_root: Path, binary: Path, quick: bool,
                      parts=("orientation", "depth", "lens", "emitter")):
    """Each comparison prints Penumbra vs Mitsuba as mapped here, vs deliberately wrong
    mappings, and Mitsuba vs itself with another seed (the noise floor)."""
    work = out_root / "conventions"
    work.mkdir(parents=True, exist_ok=True)
    size, spp = (32, 64) if quick else (64, 1024)

    if "orientation" in parts:
        check_orientation(mi, work, binary, size, spp)
    if "depth" in parts:
        check_depth(mi, work, binary, quick)
    if "lens" in parts:
        check_lens(mi, work, binary, quick)
    if "emitter" in parts:
        check_emitter(mi, work, binary, quick)


def check_orientation(mi, work, binary, size, spp):
    """Lat-long orientation and rotation: the background alone, OrientationLatLong.exr."""
    oscene = work / "orientation.gltf"
    labels = write_orientation_scene(oscene)
    print(f"lat-long orientation: OrientationLatLong.exr seen along the six axes (30-degree views, {size}x{size}, "
          f"{spp} spp), relMSE of Penumbra vs Mitsuba with to_world = rotate_y(180 + rotation) and the "
          "resampled rows [vs to_world rotate_y(rotation) | rotate_y(180 - rotation) | the raw rows | "
          "Mitsuba's other seed]")
    sheet = []
    for rotation in (0.0, 90.0, -30.0):
        env = {"kind": "latlong", "file": ORIENTATION_ENV, "rotation_degrees": rotation, "intensity": 1.0}
        settings = {"width": size, "height": size, "max_depth": 1, "environment": env, "aperture_radius": 0.0,
                    "focus_distance": 1.0}
        row_p, row_m = [], []
        for k, label in enumerate(labels):
            scene = read_gltf(oscene, k)

            def mitsuba(env_change=None, seed=3, raw=False):
                e = dict(env, **(env_change or {}))
                return render(mi, mitsuba_scene(mi, scene, dict(settings, environment=e), "independent",
                                                raw_latlong=raw), spp, seed)[0]
            exr = work / f"orient_rot{rotation:g}_{label}_penumbra.exr"
            run_penumbra(binary, penumbra_args(settings, oscene, exr, spp, 3, camera=k))
            img_p = read_exr_rgb(mi, exr)
            img_m = mitsuba()
            write_exr(mi, work / f"orient_rot{rotation:g}_{label}_mitsuba.exr", img_m)
            others = [mitsuba({"rotation_degrees": rotation - 180.0}), mitsuba({"rotation_degrees": -rotation}),
                      mitsuba(raw=True)]
            floor = rel_mse(mitsuba(seed=4), img_m)
            print(f"  rotation {rotation:4g}, view {label}: {rel_mse(img_p, img_m):.1e} [" +
                  " | ".join(f"{rel_mse(img_p, o):.1e}" for o in others) + f" | {floor:.1e}]", flush=True)
            row_p.append(img_p)
            row_m.append(img_m)
        sheet += [np.concatenate(row_p, axis=1), np.concatenate(row_m, axis=1)]
    write_png(mi, work / "orientation_sheet.png", np.concatenate(sheet, axis=0))
    print(f"  (views side by side, Penumbra above Mitsuba per rotation: {work / 'orientation_sheet.png'})")



def check_depth(mi, work, binary, quick):
    """Depth counting, mirroring and field of view on the furnace scene, small."""
    scene = load_benchmark_scene("furnace_spheres")
    settings = dict(scene["settings"], width=48, height=48)
    dspp = 64 if quick else 1024
    print(f"depth counting (furnace_spheres, 48x48, {dspp} spp): relMSE of Penumbra --max-depth P vs "
          "Mitsuba max_depth M")
    pen = {}
    for pd in (1, 2, 3):
        exr = work / f"depth_penumbra{pd}.exr"
        run_penumbra(binary, penumbra_args(settings, scene["path"], exr, dspp, 5, max_depth=pd))
        pen[pd] = read_exr_rgb(mi, exr)
    mit = {}
    for md in (2, 3, 4, 5):
        mit[md] = render(mi, mitsuba_scene(mi, scene, settings, "independent", mitsuba_depth=md), dspp, 5)[0]
        print(f"  M = {md}: " + ", ".join(f"P = {pd}: {rel_mse(pen[pd], mit[md]):.2e}" for pd in pen), flush=True)
    floor = rel_mse(render(mi, mitsuba_scene(mi, scene, settings, "independent", mitsuba_depth=3), dspp, 6)[0],
                    mit[3])
    print(f"  (Mitsuba max_depth 3 vs itself with another seed: {floor:.2e})")
    img = mit[3]
    print(f"mirroring: Penumbra P = 2 vs Mitsuba M = 3 as is {rel_mse(pen[2], img):.2e}, Mitsuba flipped "
          f"left-right {rel_mse(pen[2], img[:, ::-1]):.2e}, upside down {rel_mse(pen[2], img[::-1]):.2e}")
    fov = {}
    for f in (0.99, 1.0, 1.01):
        s2 = dict(scene, camera=dict(scene["camera"], yfov=scene["camera"]["yfov"] * f))
        fov[f] = rel_mse(pen[2], render(mi, mitsuba_scene(mi, s2, settings, "independent", mitsuba_depth=3),
                                        dspp, 5)[0])
    print("field of view: Penumbra vs Mitsuba with yfov x " + ", ".join(f"{f}: {e:.2e}" for f, e in fov.items()))
    write_png(mi, work / "depth_sheet.png", np.concatenate([np.concatenate([pen[1], pen[2], pen[3]], axis=1),
                                                          np.concatenate([mit[2], mit[3], mit[4]], axis=1)], axis=0))


def check_lens(mi, work, binary, quick):
    """The thin lens: the furnace scene with a wide aperture focused on the middle sphere;
    Mitsuba's focus distance and aperture radius off by a few percent must agree worse."""
    scene = load_benchmark_scene("furnace_spheres")
    cam = scene["camera"]
    focus = float(np.dot(np.array([0.0, 0.5, -0.45]) - cam["position"], cam["forward"]))
    settings = dict(scene["settings"], width=96, height=96, aperture_radius=0.5, focus_distance=round(focus, 4))
    lspp = 64 if quick else 1024
    exr = work / "lens_penumbra.exr"
    run_penumbra(binary, penumbra_args(settings, scene["path"], exr, lspp, 7))
    pen = read_exr_rgb(mi, exr)
    res = []
    for label, change in (("as is", {}), ("focus x 0.95", {"focus_distance": 0.95 * settings["focus_distance"]}),
                          ("focus x 1.05", {"focus_distance": 1.05 * settings["focus_distance"]}),
                          ("aperture x 0.9", {"aperture_radius": 0.45}), ("aperture x 1.1", {"aperture_radius": 0.55})):
        img = render(mi, mitsuba_scene(mi, scene, dict(settings, **change), "independent"), lspp, 7)[0]
        res.append(f"{label} {rel_mse(pen, img):.2e}")
        if not change:
            write_png(mi, work / "lens_sheet.png", np.concatenate([pen, img], axis=1))
            floor = rel_mse(render(mi, mitsuba_scene(mi, scene, settings, "independent"), lspp, 8)[0], img)
    print(f"thin lens (furnace_spheres, 96x96, {lspp} spp, aperture 0.5, focus {settings['focus_distance']} on the "
          f"middle sphere): Penumbra vs Mitsuba " + ", ".join(res) + f"; Mitsuba vs itself {floor:.2e}")


def check_emitter(mi, work, binary, quick):
    """Area lights on cornell_box, small and without roulette: depth counting with an emitter
    (Mitsuba max_depth = Penumbra's, not one more), and sidedness: the scene again with the lamp
    turned to face the ceiling, which Penumbra's two-sided emitters render as before and
    Mitsuba's one-sided lamp (no back-facing copy) lights only through the 2 cm gap."""
    name = "cornell_box"
    scene = load_benchmark_scene(name)
    settings = {k: v for k, v in scene["settings"].items() if k != "roulette_depth"}
    settings.update(width=48, height=48)
    espp = 64 if quick else 1024
    print(f"emitter depth counting ({name}, 48x48, {espp} spp): relMSE of Penumbra --max-depth P vs "
          "Mitsuba max_depth M")
    pen = {}
    for pd in (1, 2, 3):
        exr = work / f"emitter_depth_penumbra{pd}.exr"
        run_penumbra(binary, penumbra_args(settings, scene["path"], exr, espp, 5, max_depth=pd))
        pen[pd] = read_exr_rgb(mi, exr)
    for md in (1, 2, 3, 4):
        img = render(mi, mitsuba_scene(mi, scene, settings, "independent", mitsuba_depth=md), espp, 5)[0]
        print(f"  M = {md}: " + ", ".join(f"P = {pd}: {rel_mse(pen[pd], img):.2e}" for pd in pen), flush=True)

    depth = 4
    s4 = dict(settings, max_depth=depth)
    flipped = dict(SCENES[name], quads=[dict(q, corners=q["corners"][::-1]) if q["name"] == "lamp" else q
                                        for q in SCENES[name]["quads"]])
    up_path = write_scene(f"{name}_lamp_up", flipped, work)
    up = read_gltf(up_path)
    assert all(m["normals"][0][1] > 0 for m in up["meshes"] if m["name"].startswith("lamp")), "lamp not turned"
    print(f"emitter sidedness ({name}, 48x48, {espp} spp, max depth {depth}; the lamp facing down as in the scene, "
          "then turned to face the ceiling): relMSE")
    images = {}
    for label, sc, path in (("down", scene, scene["path"]), ("up", up, up_path)):
        exr = work / f"emitter_lamp_{label}_penumbra.exr"
        run_penumbra(binary, penumbra_args(s4, path, exr, espp, 6))
        images[label] = read_exr_rgb(mi, exr)
        two = render(mi, mitsuba_scene(mi, sc, s4, "independent"), espp, 6)[0]
        one = render(mi, mitsuba_scene(mi, sc, s4, "independent", two_sided_emitters=False), espp, 6)[0]
        floor = rel_mse(render(mi, mitsuba_scene(mi, sc, s4, "independent"), espp, 7)[0], two)
        print(f"  lamp {label:4s}: Penumbra vs Mitsuba two-sided {rel_mse(images[label], two):.2e}, vs one-sided "
              f"{rel_mse(images[label], one):.2e} (image means: Penumbra {images[label].mean():.4f}, Mitsuba "
              f"two-sided {two.mean():.4f}, one-sided {one.mean():.4f}); Mitsuba vs itself {floor:.2e}", flush=True)
    print(f"  Penumbra, lamp down vs lamp up (the same seed): {rel_mse(images['up'], images['down']):.2e}")


def check_samplers(mi, names, quick):
    """Each Mitsuba sampler's converged mean against the independent sampler's, by 8 x 8
    blocks: the rms and largest relative block difference, next to two independent renders'
    (the noise yardstick)."""
    size, spp = (32, 256) if quick else (64, 4096)
    k = 8
    for name in names:
        scene = load_benchmark_scene(name)
        settings = dict(scene["settings"], width=size, height=size)

        def blocks(img):
            return img.reshape(size // k, k, size // k, k, 3).mean(axis=(1, 3))
        ind = [render(mi, mitsuba_scene(mi, scene, settings, "independent"), spp, seed)[0].astype(np.float64)
               for seed in (51, 52)]
        base = blocks(0.5 * (ind[0] + ind[1]))

        def stats(img, ref):
            rel = (blocks(img) - ref) / np.maximum(ref, 1e-3)
            return float(np.sqrt(np.mean(rel ** 2))), float(np.abs(rel).max())
        noise = stats(ind[0], blocks(ind[1]))
        print(f"{name} ({size}x{size}, {spp} spp each, 8x8 blocks): independent seed 51 vs 52: rms "
              f"{100 * noise[0]:.2f}%, max {100 * noise[1]:.2f}% (noise)")
        for s in SAMPLERS[1:]:
            img = render(mi, mitsuba_scene(mi, scene, settings, s), spp, 53)[0].astype(np.float64)
            r = stats(img, base)
            print(f"  {s:12s} vs independent (both seeds): rms {100 * r[0]:.2f}%, max {100 * r[1]:.2f}%", flush=True)


# --------------------------------------------------------------------------------------------

def main(argv=None):
    ap = argparse.ArgumentParser(prog="mitsuba-reference.sh", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="all", help="a scene name (" + ", ".join(SCENES) + ") or all")
    ap.add_argument("--out", type=Path, default=None, help="output folder (default out/mitsuba; "
                    "out/mitsuba-quick with --quick)")
    ap.add_argument("--quick", action="store_true", help="tiny images and few spp: a smoke run")
    ap.add_argument("--samplers", default=",".join(SAMPLERS), help="samplers to try (comma-separated)")
    ap.add_argument("--write-scenes", action="store_true", help="(re)write tests/data/accuracy/*.gltf + .bin")
    ap.add_argument("--penumbra-check", action="store_true",
                    help="render the scenes with penumbra-render and compare with DIR's reference.exr")
    ap.add_argument("--penumbra-spp", type=int, default=2048, help="spp per Penumbra seed (two seeds)")
    ap.add_argument("--check-conventions", nargs="?", const="orientation,depth,lens,emitter", default=None,
                    metavar="CHECKS", help="the Penumbra-vs-Mitsuba convention checks (default all of "
                    "orientation,depth,lens,emitter); results under DIR/conventions/")
    ap.add_argument("--check-samplers", action="store_true",
                    help="each Mitsuba sampler's converged mean against the independent sampler's")
    ap.add_argument("--penumbra", type=Path, default=DEFAULT_PENUMBRA, help="the penumbra-render binary")
    args = ap.parse_args(argv)
    out_root = args.out or (REPO / "out" / ("mitsuba-quick" if args.quick else "mitsuba"))
    out_root = out_root if out_root.is_absolute() else Path.cwd() / out_root

    if args.write_scenes:
        for name in scene_names(args.scene):
            print(f"wrote {write_scene(name, SCENES[name], SCENE_DIR).relative_to(REPO)}")
        return 0
    names = scene_names(args.scene)
    for name in names:  # fail before any work when a scene is missing
        load_benchmark_scene(name)
    mi, dr = load_mitsuba()
    if args.check_conventions:
        check_conventions(mi, out_root, args.penumbra, args.quick, args.check_conventions.split(","))
        return 0
    if args.check_samplers:
        check_samplers(mi, names, args.quick)
        return 0
    if args.penumbra_check:
        penumbra_check(mi, names, out_root, args.penumbra, args.penumbra_spp)
        return 0
    samplers = [s for s in args.samplers.split(",") if s]
    for s in samplers:
        if s not in SAMPLERS:
            die(f"unknown sampler '{s}' (known: {', '.join(SAMPLERS)})")
    for name in names:
        run_scene(mi, dr, name, out_root, args.quick, samplers)
    return 0


if __name__ == "__main__":
    sys.exit(main())
