#!/usr/bin/env python3
"""Writes Penumbra's product scene (tests/data/product/): a textured glTF 2.0 asset shaped like
a typical product shot, made for Penumbra, public domain. An enamel bottle with a printed
label and fluted glaze, a brushed-aluminium cap with a knurled grip, a quilted-leather plinth,
a dimpled rubber ball and an oak floor: five materials, each with a normal map, and
SIDE x SIDE textures (default 2048), as an asset from a content pipeline carries them. One
camera, no lights (the environment lights it), no occlusion textures (Penumbra's raster
shading has no ambient occlusion, so a comparison with a renderer that applies one stays
fair).

  python3 scripts/make_product_scene.py OUT_DIR [--side N]

writes product.gltf, product.bin and the PNG textures into OUT_DIR (standard library only).
The textures are built row by row from runs of flat colour and patterns that repeat along
a row, so the PNGs compress well (a few MB for ten 2048 x 2048 textures) while every texel is
still sampled at full resolution by a renderer. Geometry helpers come from
scripts/make_gallery_scene.py."""

import argparse
import json
import math
import os

from make_gallery_scene import box, hash01, lathe, pack_meshes, png_file, quad_floor, sphere


def write_png(path, side, rows, channels=3):
    """An 8-bit RGB PNG of side x side from an iterable of row byte strings."""
    raw = bytearray()
    for row in rows:
        if len(row) != side * channels:
            raise ValueError(f"{path}: row of {len(row)} bytes, expected {side * channels}")
        raw.append(0)  # filter none: repeats along a row and between rows are what deflate finds
        raw.extend(row)

    png_file(path, side, side, raw)


def px(c):
    return bytes(max(0, min(255, int(round(v)))) for v in c)


def encode_normal(dx, dy):
    """A tangent-space normal from height slopes, as glTF stores it (0.5 + 0.5 n)."""
    n = (-dx, -dy, 1.0)
    length = math.sqrt(sum(v * v for v in n))
    return px(127.5 + 127.5 * v / length for v in n)


FLAT_NORMAL = encode_normal(0.0, 0.0)


def periodic_row(side, period, pixel):
    """A row of side pixels that repeats every `period` pixels: pixel(x) for x < period."""
    tile = b"".join(pixel(x) for x in range(period))
    return (tile * (side // period + 1))[: side * 3]


# Bottle: u runs around the body, v from the shoulder (0) to the foot (1). A label band in the
# middle: cream paper with gold rules, lines of "text" (dashes of hashed widths) and a barcode.
LABEL = (0.35, 0.68)


def bottle_color(side):
    glaze_top, glaze_bottom = (18, 70, 84), (10, 40, 52)
    paper, ink, gold = (232, 224, 204), (40, 34, 30), (176, 138, 64)
    rows, cache = [], {}
    for y in range(side):
        v = (y + 0.5) / side
        if not LABEL[0] <= v < LABEL[1]:
            t = v  # a gentle vertical gradient in the glaze
            c = tuple(a + (b - a) * t for a, b in zip(glaze_top, glaze_bottom))
            rows.append(px(c) * side)
            continue
        lv = (v - LABEL[0]) / (LABEL[1] - LABEL[0])
        if lv < 0.03 or lv > 0.97 or 0.06 < lv < 0.075 or 0.925 < lv < 0.94:
            rows.append(px(gold) * side)
            continue
        line = int(lv * 24)  # 24 lines of text across the label
        within = lv * 24 - line
        key = (line, within > 0.25 and within < 0.7)
        if key not in cache:
            row = bytearray(px(paper) * side)
            if key[1] and 3 <= line <= 20:
                # Words: dashes of hashed lengths between u = 0.08 and 0.42 (the label's front).
                x = int(0.08 * side)
                word = 0
                while x < int(0.42 * side):
                    w = int(side * (0.006 + 0.02 * hash01(line, word)))
                    row[3 * x : 3 * (x + w)] = px(ink) * max(0, min(w, side - x))
                    x += w + int(side * 0.006)
                    word += 1
            if 8 <= line <= 17:  # the barcode, u = 0.55 .. 0.7
                x = int(0.55 * side)
                bar = 0
                while x < int(0.7 * side):
                    w = max(1, int(side * 0.0015 * (1 + 3 * hash01(bar, 11))))
                    if bar % 2 == 0:
                        row[3 * x : 3 * (x + w)] = px(ink) * w
                    x += w
                    bar += 1
            cache[key] = bytes(row)
        rows.append(cache[key])
    return rows


def bottle_normal(side):
    flutes = 48  # vertical flutes in the glaze, none under the label
    fluted = periodic_row(side, side // flutes,
                          lambda x: encode_normal(0.5 * math.sin(2 * math.pi * (x + 0.5) * flutes / side), 0.0))
    rows = []
    for y in range(side):
        v = (y + 0.5) / side
        edge = min(abs(v - LABEL[0]), abs(v - LABEL[1]))
        if edge < 0.004:  # the label's edges: a small step
            rows.append(encode_normal(0.0, 2.0 if v < 0.5 else -2.0) * side)
        elif LABEL[0] <= v < LABEL[1]:
            rows.append(FLAT_NORMAL * side)
        else:
            rows.append(fluted)
    return rows


# Cap: u around, v from the top (0) down the skirt (1). Brushed along u: the roughness streaks
# are constant along a row; a knurled grip band in the lower half.
KNURL = (0.42, 0.86)


def cap_mr(side):
    rows = []
    for y in range(side):
        streak = hash01(y // 3, 5)  # streaks 3 texels wide
        rough = 0.22 + 0.16 * streak
        rows.append(px((0, 255 * rough, 255)) * side)  # G roughness, B metallic
    return rows


def cap_normal(side):
    period = max(8, side // 128)

    def knurl(x, y):
        # Two sets of diagonal grooves: a diamond knurl.
        a = math.sin(2 * math.pi * (x + y) / period)
        b = math.sin(2 * math.pi * (x - y) / period)
        return encode_normal(0.8 * (a + b), 0.8 * (a - b))

    knurl_rows = [periodic_row(side, period, lambda x, y=y: knurl(x, y)) for y in range(period)]
    rows = []
    for y in range(side):
        v = (y + 0.5) / side
        if KNURL[0] <= v < KNURL[1]:
            rows.append(knurl_rows[y % period])
        else:
            rows.append(FLAT_NORMAL * side)
    return rows


# Leather plinth: quilted diamonds (a pillow per cell, a seam with stitches between), 8 x 8 cells.
def leather_cell(side):
    cells = 8
    cell = side // cells

    def height_slope(x, y):
        # Diamond coordinates: the seam lies where |p| + |q| = 1.
        p = (x + 0.5) / cell * 2 - 1
        q = (y + 0.5) / cell * 2 - 1
        d = abs(p) + abs(q)
        if d > 1:  # the neighbouring diamond, folded back into this one
            p = p - math.copysign(1, p)
            q = q - math.copysign(1, q)
            d = abs(p) + abs(q)
        # Pillow height h = (1 - d)^0.5 near the seam, flat in the middle.
        s = 1.0 - d
        g = 0.0 if s > 0.25 else 3.0 * (0.25 - s) / 0.25
        dx = -g * math.copysign(1, p)
        dy = -g * math.copysign(1, q)
        return dx, dy, s

    colour, normal = [], []
    for y in range(cell):
        crow, nrow = bytearray(), bytearray()
        for x in range(cell):
            dx, dy, s = height_slope(x, y)
            stitch = s < 0.06 and ((x + y) // 6) % 2 == 0
            if stitch:
                crow += px((180, 160, 120))
            else:
                shade = 0.75 + 0.25 * min(1.0, s / 0.3)
                crow += px((92 * shade, 46 * shade, 26 * shade))
            nrow += encode_normal(dx, dy)
        colour.append(bytes(crow) * cells)
        normal.append(bytes(nrow) * cells)
    return colour, normal


def repeat_rows(cell_rows, side):
    return [cell_rows[y % len(cell_rows)] for y in range(side)]


# Oak floor: planks along u, 16 across v, staggered ends; grain streaks constant along a plank.
def floor_textures(side):
    planks = 16
    h = side // planks
    colour, normal, mr = [], [], []
    for y in range(side):
        plank, within = divmod(y, h)
        offset = int(side * hash01(plank, 1)) % side
        ends = sorted({offset, (offset + side // 2) % side})
        grain = 0.85 + 0.15 * math.sin(2 * math.pi * (within / h * (2 + 3 * hash01(plank, 2)) + hash01(plank, 3)))
        base = 0.8 + 0.2 * hash01(plank, 4)
        c = px((150 * base * grain, 104 * base * grain, 62 * base * grain))
        gap = within < 3 or within >= h - 3
        if gap:
            crow = px((60, 42, 28)) * side
            nrow = encode_normal(0.0, 2.5 if within < 3 else -2.5) * side
            mrow = px((0, 230, 0)) * side
        else:
            crow = bytearray(c * side)
            nrow = bytearray(FLAT_NORMAL * side)
            for e in ends:  # plank ends: a dark seam across the plank
                for x in range(max(0, e - 2), min(side, e + 2)):
                    crow[3 * x : 3 * x + 3] = px((60, 42, 28))
                    nrow[3 * x : 3 * x + 3] = encode_normal(2.5 if x < e else -2.5, 0.0)
            crow, nrow = bytes(crow), bytes(nrow)
            mrow = px((0, 255 * (0.45 + 0.15 * (1 - grain) / 0.3), 0)) * side
        colour.append(crow)
        normal.append(nrow)
        mr.append(mrow)
    return colour, normal, mr


# Ball: golf-ball dimples on a square grid in uv (a sphere's uv, so they crowd at the poles).
def ball_normal(side):
    period = max(16, side // 64)
    r = 0.42 * period

    def dimple(x, y):
        dx, dy = (x + 0.5) % period - period / 2, (y + 0.5) % period - period / 2
        d = math.hypot(dx, dy)
        if d >= r:
            return FLAT_NORMAL
        # A spherical cup: slope grows toward the rim.
        k = 1.2 / r
        return encode_normal(k * dx, k * dy)

    cell = [periodic_row(side, period, lambda x, y=y: dimple(x, y)) for y in range(period)]
    return repeat_rows(cell, side)


def by_arc_length(profile, count):
    """count points spaced evenly along the polyline `profile`, its corners kept."""
    lengths = [math.dist(a, b) for a, b in zip(profile, profile[1:])]
    total = sum(lengths)
    points = []
    for i, (a, b) in enumerate(zip(profile, profile[1:])):
        steps = max(1, round(count * lengths[i] / total))
        points += [(a[0] + (b[0] - a[0]) * k / steps, a[1] + (b[1] - a[1]) * k / steps) for k in range(steps)]
    return points + [profile[-1]]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default=".")
    ap.add_argument("--side", type=int, default=2048, help="texture side in texels (a multiple of 128)")
    a = ap.parse_args()
    side = a.side
    if side < 128 or side % 128:
        ap.error("--side must be a multiple of 128")
    os.makedirs(a.out, exist_ok=True)

    leather_colour, leather_norm = leather_cell(side)
    floor_colour, floor_norm, floor_mr = floor_textures(side)
    textures = {
        "bottle_color.png": bottle_color(side),
        "bottle_normal.png": bottle_normal(side),
        "cap_mr.png": cap_mr(side),
        "cap_normal.png": cap_normal(side),
        "leather_color.png": repeat_rows(leather_colour, side),
        "leather_normal.png": repeat_rows(leather_norm, side),
        "floor_color.png": floor_colour,
        "floor_normal.png": floor_norm,
        "floor_mr.png": floor_mr,
        "ball_normal.png": ball_normal(side),
    }
    for name, rows in textures.items():
        write_png(os.path.join(a.out, name), side, rows)

    # Profiles from the rim underneath up and over the top, so that lathe's normals face out;
    # resampled evenly along their length, so that texture v is proportional to arc length
    # (0 at the top) and the label and the grip land on the straight sides.
    bottle_profile = [(0.0, 0.0), (0.085, 0.0), (0.095, 0.008), (0.1, 0.03), (0.1, 0.19), (0.094, 0.215),
                      (0.07, 0.245), (0.04, 0.262), (0.03, 0.27), (0.03, 0.29)]
    body = lathe(by_arc_length(bottle_profile, 120), 96)
    cap_profile = [(0.03, 0.276), (0.036, 0.276), (0.04, 0.28), (0.04, 0.34), (0.036, 0.345), (0.0, 0.345)]
    cap = lathe(by_arc_length(cap_profile, 60), 96)

    def lift(mesh, dy):
        pos, nrm, uv, tan, idx = mesh
        return [(p[0], p[1] + dy, p[2]) for p in pos], nrm, uv, tan, idx

    plinth_height = 0.06
    meshes = [
        ("bottle", lift(body, plinth_height), 0),
        ("cap", lift(cap, plinth_height), 1),
        ("plinth", box((0.2, plinth_height / 2, 0.16), (0.0, plinth_height / 2, 0.0), 1.0), 2),
        ("ball", sphere(0.055, (0.27, 0.055, 0.14), 64, 32), 4),
        ("floor", quad_floor(1.5, 3.0), 3),
    ]
    blob, views, accessors, gltf_meshes, nodes = pack_meshes(meshes)
    # The camera: a metre away, level with the shoulder, looking 12 degrees down at the label.
    pitch = math.radians(-12.0)
    nodes.append({"name": "camera", "camera": 0, "translation": [0.05, 0.42, 1.0],
                  "rotation": [math.sin(pitch / 2), 0.0, 0.0, math.cos(pitch / 2)]})

    tex = {n: i for i, n in enumerate(textures)}
    gltf = {
        "asset": {"version": "2.0", "generator": "Penumbra scripts/make_product_scene.py",
                  "copyright": "public domain (CC0), written for Penumbra"},
        "scene": 0,
        "scenes": [{"nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "meshes": gltf_meshes,
        "cameras": [{"name": "product shot", "type": "perspective",
                     "perspective": {"yfov": 0.5, "znear": 0.02, "zfar": 50.0}}],
        "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}],
        "images": [{"uri": n} for n in textures],
        "textures": [{"sampler": 0, "source": i} for i in range(len(textures))],
        "materials": [
            {"name": "enamel and label", "pbrMetallicRoughness": {
                "baseColorTexture": {"index": tex["bottle_color.png"]}, "metallicFactor": 0.0,
                "roughnessFactor": 0.22},
             "normalTexture": {"index": tex["bottle_normal.png"]}},
            {"name": "brushed aluminium", "pbrMetallicRoughness": {
                "baseColorFactor": [0.91, 0.92, 0.92, 1.0],
                "metallicRoughnessTexture": {"index": tex["cap_mr.png"]}, "metallicFactor": 1.0,
                "roughnessFactor": 1.0},
             "normalTexture": {"index": tex["cap_normal.png"], "scale": 0.7}},
            {"name": "quilted leather", "pbrMetallicRoughness": {
                "baseColorTexture": {"index": tex["leather_color.png"]}, "metallicFactor": 0.0,
                "roughnessFactor": 0.55},
             "normalTexture": {"index": tex["leather_normal.png"]}},
            {"name": "oak floor", "pbrMetallicRoughness": {
                "baseColorTexture": {"index": tex["floor_color.png"]},
                "metallicRoughnessTexture": {"index": tex["floor_mr.png"]}, "metallicFactor": 1.0,
                "roughnessFactor": 1.0},
             "normalTexture": {"index": tex["floor_normal.png"]}},
            {"name": "dimpled rubber", "pbrMetallicRoughness": {
                "baseColorFactor": [0.85, 0.32, 0.06, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.5},
             "normalTexture": {"index": tex["ball_normal.png"], "scale": 0.8}},
        ],
        "buffers": [{"uri": "product.bin", "byteLength": len(blob)}],
        "bufferViews": views,
        "accessors": accessors,
    }
    with open(os.path.join(a.out, "product.bin"), "wb") as f:
        f.write(blob)
    with open(os.path.join(a.out, "product.gltf"), "w") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")
    total = sum(os.path.getsize(os.path.join(a.out, n)) for n in list(textures) + ["product.bin", "product.gltf"])
    print(f"wrote {os.path.join(a.out, 'product.gltf')}: {len(textures)} textures of {side}x{side}, "
          f"{total / 1e6:.2f} MB in all")


if __name__ == "__main__":
    main()
