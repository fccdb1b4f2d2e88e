#!/usr/bin/env python3
"""Writes Penumbra's gallery scene (README "Gallery"): a textured glTF 2.0 still life made
for Penumbra, public domain. A ceramic vase (a lathe profile) with a painted base colour and
a normal map of fine ribs, a brushed-metal sphere whose metallic-roughness texture scratches
it, a tiled box with grout in its normal map, on a tiled floor; one camera. Everything is
procedural, so the script is the source: python3 scripts/make_gallery_scene.py OUT_DIR
writes gallery.gltf, gallery.bin and the PNG textures there (standard library only)."""

import json
import math
import os
import struct
import sys
import zlib

TEX = 256  # texture side


def png_file(path, width, height, raw):
    """Writes an 8-bit RGB PNG whose filtered scanlines (a filter byte, then the row) are `raw`."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(bytes(raw), 9)))
        f.write(chunk(b"IEND", b""))


def png(path, width, height, pixel):
    """An 8-bit RGB PNG from pixel(x, y) -> (r, g, b) in 0..255."""
    rows = bytearray()
    for y in range(height):
        rows.append(0)
        for x in range(width):
            rows.extend(bytes(max(0, min(255, int(round(c)))) for c in pixel(x, y)))
    png_file(path, width, height, rows)


def normal_pixel(dx, dy):
    """A tangent-space normal from height slopes, encoded as glTF wants (0.5 + 0.5 n)."""
    n = (-dx, -dy, 1.0)
    length = math.sqrt(sum(c * c for c in n))
    return tuple(127.5 + 127.5 * c / length for c in n)


def hash01(i, j):
    h = (i * 73856093) ^ (j * 19349663) ^ 0x5BD1E995
    h = (h ^ (h >> 13)) * 0x27D4EB2D & 0xFFFFFFFF
    return ((h ^ (h >> 15)) & 0xFFFF) / 65535.0


# Textures -----------------------------------------------------------------------------------

def vase_color(x, y):  # glaze bands and a wave, sRGB
    u, v = x / TEX, y / TEX
    band = 0.5 + 0.5 * math.sin(2 * math.pi * (6 * v + 0.15 * math.sin(2 * math.pi * 3 * u)))
    deep, light = (22, 58, 112), (214, 196, 160)
    return tuple(d + (l - d) * band ** 3 for d, l in zip(deep, light))


def vase_normal(x, y):  # fine horizontal ribs
    v = y / TEX
    return normal_pixel(0.0, 0.6 * math.cos(2 * math.pi * 48 * v))


def metal_mr(x, y):  # G roughness, B metallic: scratches of low roughness on a rough metal
    s = 0.0
    for k in range(6):
        a = hash01(k, 7) * math.pi
        d = abs((x - TEX / 2) * math.sin(a) - (y - TEX / 2) * math.cos(a) + (hash01(k, 3) - 0.5) * TEX)
        s = max(s, max(0.0, 1.0 - d / 1.5))
    rough = 0.45 - 0.35 * s
    return (0, 255 * rough, 255)


def tile_color(x, y):  # glazed tiles with grout, each tile its own shade
    cells = 4
    i, j = x * cells // TEX, y * cells // TEX
    fx, fy = (x * cells % TEX) / TEX, (y * cells % TEX) / TEX
    grout = min(fx, 1 - fx, fy, 1 - fy) < 0.04
    if grout:
        return (150, 146, 138)
    shade = 0.8 + 0.2 * hash01(i, j)
    return (196 * shade, 92 * shade, 60 * shade)


def tile_normal(x, y):  # the grout is a groove
    cells = 4
    fx, fy = (x * cells % TEX) / TEX, (y * cells % TEX) / TEX

    def slope(f):
        if f < 0.05:
            return -3.0 * (0.05 - f) / 0.05
        if f > 0.95:
            return 3.0 * (f - 0.95) / 0.05
        return 0.0

    return normal_pixel(slope(fx), -slope(fy))


def floor_color(x, y):  # a large light and dark checker with a little mottling
    c = ((x * 2 // TEX) + (y * 2 // TEX)) % 2
    base = (200, 198, 192) if c else (70, 72, 78)
    m = 0.92 + 0.08 * hash01(x // 8, y // 8)
    return tuple(b * m for b in base)


# Geometry -----------------------------------------------------------------------------------

def lathe(profile, segments):
    """A surface of revolution about +y from (radius, height) points: positions, normals,
    uvs, tangents (along the turn) and indices."""
    pos, nrm, uv, tan, idx = [], [], [], [], []
    rows = len(profile)
    for i, (r, h) in enumerate(profile):
        # the profile's own normal (outward), from its neighbours
        r0, h0 = profile[max(i - 1, 0)]
        r1, h1 = profile[min(i + 1, rows - 1)]
        dr, dh = r1 - r0, h1 - h0
        ln = math.hypot(dr, dh) or 1.0
        pn = (dh / ln, -dr / ln)
        for s in range(segments + 1):
            a = 2 * math.pi * s / segments
            ca, sa = math.cos(a), math.sin(a)
            pos.append((r * ca, h, r * sa))
            nrm.append((pn[0] * ca, pn[1], pn[0] * sa))
            uv.append((s / segments, 1.0 - i / (rows - 1)))
            tan.append((-sa, 0.0, ca, 1.0))
    for i in range(rows - 1):
        for s in range(segments):
            a = i * (segments + 1) + s
            b = a + segments + 1
            idx += [a, b, a + 1, a + 1, b, b + 1]  # counter-clockwise seen from outside
    return pos, nrm, uv, tan, idx


def sphere(radius, centre, segments=48, rings=24):
    profile = []
    for i in range(rings + 1):
        t = math.pi * i / rings
        profile.append((radius * math.sin(t), -radius * math.cos(t)))
    pos, nrm, uv, tan, idx = lathe(profile, segments)
    pos = [(p[0] + centre[0], p[1] + centre[1], p[2] + centre[2]) for p in pos]
    return pos, nrm, uv, tan, idx


def box(half, centre, uv_scale):
    pos, nrm, uv, tan, idx = [], [], [], [], []
    axes = [((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
            ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
            ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0))]
    for n, t, b in axes:
        base = len(pos)
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            p = tuple(centre[k] + half[k] * (n[k] + su * t[k] + sv * b[k]) for k in range(3))
            pos.append(p)
            nrm.append(n)
            uv.append(((su + 1) / 2 * uv_scale, (1 - (sv + 1) / 2) * uv_scale))
            tan.append((t[0], t[1], t[2], -1.0))  # v runs against b
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return pos, nrm, uv, tan, idx


def quad_floor(half, uv_scale):
    pos = [(-half, 0, half), (half, 0, half), (half, 0, -half), (-half, 0, -half)]
    nrm = [(0, 1, 0)] * 4
    uv = [(0, uv_scale), (uv_scale, uv_scale), (uv_scale, 0), (0, 0)]
    tan = [(1, 0, 0, -1)] * 4
    return pos, nrm, uv, tan, [0, 1, 2, 0, 2, 3]


def pack_meshes(meshes):
    """The glTF buffer of `meshes` ((name, (positions, normals, uvs, tangents, indices),
    material) each): the binary blob, its buffer views and accessors, one mesh and one node per
    entry, each view on a 4-byte boundary."""
    blob = bytearray()
    views, accessors, gltf_meshes, nodes = [], [], [], []

    def add(data, fmt, count, comps, kind, target, minmax=None):
        while len(blob) % 4:
            blob.append(0)
        offset = len(blob)
        for d in data:
            blob.extend(struct.pack(fmt, *(d if isinstance(d, tuple) else (d,))))
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(blob) - offset, "target": target})
        acc = {"bufferView": len(views) - 1, "componentType": comps, "count": count, "type": kind}
        if minmax:
            acc["min"], acc["max"] = minmax
        accessors.append(acc)
        return len(accessors) - 1

    for name, (pos, nrm, uv, tan, idx), material in meshes:
        lo = [min(p[k] for p in pos) for k in range(3)]
        hi = [max(p[k] for p in pos) for k in range(3)]
        attrs = {
            "POSITION": add(pos, "<3f", len(pos), 5126, "VEC3", 34962, (lo, hi)),
            "NORMAL": add(nrm, "<3f", len(nrm), 5126, "VEC3", 34962),
            "TEXCOORD_0": add(uv, "<2f", len(uv), 5126, "VEC2", 34962),
            "TANGENT": add(tan, "<4f", len(tan), 5126, "VEC4", 34962),
        }
        indices = add(idx, "<I", len(idx), 5125, "SCALAR", 34963)
        gltf_meshes.append({"name": name, "primitives": [
            {"attributes": attrs, "indices": indices, "material": material}]})
        nodes.append({"name": name, "mesh": len(gltf_meshes) - 1})
    return blob, views, accessors, gltf_meshes, nodes


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    os.makedirs(out, exist_ok=True)
    textures = {
        "vase_color.png": vase_color, "vase_normal.png": vase_normal, "metal_mr.png": metal_mr,
        "tile_color.png": tile_color, "tile_normal.png": tile_normal, "floor_color.png": floor_color,
    }
    for name, f in textures.items():
        png(os.path.join(out, name), TEX, TEX, f)

    vase_profile = [(0.0, 0.0), (0.16, 0.0), (0.22, 0.08), (0.26, 0.2), (0.25, 0.32), (0.18, 0.45),
                    (0.11, 0.55), (0.10, 0.63), (0.14, 0.70), (0.15, 0.72)]
    meshes = [
        ("vase", lathe(vase_profile, 64), 0),
        ("sphere", sphere(0.18, (0.55, 0.18, 0.15)), 1),
        ("box", box((0.17, 0.17, 0.17), (-0.55, 0.17, -0.1), 1.0), 2),
        ("floor", quad_floor(2.0, 4.0), 3),
    ]
    blob, views, accessors, gltf_meshes, nodes = pack_meshes(meshes)
    nodes.append({"name": "camera", "camera": 0, "translation": [0.0, 0.62, 1.9],
                  "rotation": [-0.1045, 0.0, 0.0, 0.9945]})

    images = [{"uri": n} for n in textures]
    tex = {n: i for i, n in enumerate(textures)}
    gltf = {
        "asset": {"version": "2.0", "generator": "Penumbra scripts/make_gallery_scene.py",
                  "copyright": "public domain (CC0), written for Penumbra"},
        "scene": 0,
        "scenes": [{"nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "meshes": gltf_meshes,
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.62, "aspectRatio": 1.5, "znear": 0.05}}],
        "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}],
        "images": images,
        "textures": [{"sampler": 0, "source": i} for i in range(len(images))],
        "materials": [
            {"name": "glazed ceramic", "pbrMetallicRoughness": {
                "baseColorTexture": {"index": tex["vase_color.png"]}, "metallicFactor": 0.0, "roughnessFactor": 0.18},
             "normalTexture": {"index": tex["vase_normal.png"], "scale": 0.6}, "doubleSided": True},
            {"name": "scratched steel", "pbrMetallicRoughness": {
                "baseColorFactor": [0.86, 0.84, 0.8, 1.0],
                "metallicRoughnessTexture": {"index": tex["metal_mr.png"]}, "metallicFactor": 1.0,
                "roughnessFactor": 1.0}},
            {"name": "terracotta tiles", "pbrMetallicRoughness": {
                "baseColorTexture": {"index": tex["tile_color.png"]}, "metallicFactor": 0.0, "roughnessFactor": 0.4},
             "normalTexture": {"index": tex["tile_normal.png"]}},
            {"name": "floor", "pbrMetallicRoughness": {
                "baseColorTexture": {"index": tex["floor_color.png"]}, "metallicFactor": 0.0, "roughnessFactor": 0.6}},
        ],
        "buffers": [{"uri": "gallery.bin", "byteLength": len(blob)}],
        "bufferViews": views,
        "accessors": accessors,
    }
    with open(os.path.join(out, "gallery.bin"), "wb") as f:
        f.write(blob)
    with open(os.path.join(out, "gallery.gltf"), "w") as f:
        json.dump(gltf, f, indent=1)
    print("wrote", os.path.join(out, "gallery.gltf"))


if __name__ == "__main__":
    main()
