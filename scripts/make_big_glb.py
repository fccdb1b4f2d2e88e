#!/usr/bin/env python3
"""Writes a large glTF binary (.glb) for load and BVH-build measurements: a rippled grid of
about N triangles (POSITION, NORMAL, u32 indices) in one mesh. With --normal-map it also has
TEXCOORD_0 (mirrored in u about x = 0, as mirrored models are) and a normal-mapped material
without TANGENT, so the loader generates MikkTSpace tangents. Python standard library only.

    scripts/make_big_glb.py out/big.glb 2000000
    scripts/make_big_glb.py --normal-map out/big_uv.glb 2000000
"""
import base64
import json
import math
import struct
import sys
import zlib
from array import array


def flat_normal_png():
    """A 1x1 RGBA PNG holding the flat normal (128, 128, 255)."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    header = struct.pack(">IIBBBBB", 1, 1, 8, 6, 0, 0, 0)
    pixels = zlib.compress(bytes([0, 128, 128, 255, 255]))
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", pixels) + chunk(b"IEND", b"")


def main():
    args = sys.argv[1:]
    normal_map = "--normal-map" in args
    args = [a for a in args if a != "--normal-map"]
    if len(args) != 2:
        sys.exit("usage: make_big_glb.py [--normal-map] OUT.glb TRIANGLES")
    out, target = args[0], int(args[1])
    side = max(1, int(math.sqrt(target / 2)))  # side x side quads, two triangles each
    n = side + 1
    pos, nrm, uv = array("f"), array("f"), array("f")
    for j in range(n):
        for i in range(n):
            x, z = i / side * 20 - 10, j / side * 20 - 10
            uv.extend((abs(x) / 10, j / side))
            y = 0.3 * math.sin(x * 3) * math.cos(z * 2)
            dx, dz = 0.9 * math.cos(x * 3) * math.cos(z * 2), -0.6 * math.sin(x * 3) * math.sin(z * 2)
            length = math.sqrt(dx * dx + 1 + dz * dz)
            pos.extend((x, y, z))
            nrm.extend((-dx / length, 1 / length, -dz / length))
    idx = array("I")
    for j in range(side):
        for i in range(side):
            a = j * n + i
            idx.extend((a, a + n, a + 1, a + 1, a + n, a + n + 1))
    blob = pos.tobytes() + nrm.tobytes() + idx.tobytes()
    views = [(0, len(pos) * 4), (len(pos) * 4, len(nrm) * 4), (len(pos) * 8, len(idx) * 4)]
    if normal_map:
        views.append((len(blob), len(uv) * 4))
        blob += uv.tobytes()
    doc = {
        "asset": {"version": "2.0", "generator": "penumbra scripts/make_big_glb.py"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
        "buffers": [{"byteLength": len(blob)}],
        "bufferViews": [{"buffer": 0, "byteOffset": o, "byteLength": l} for o, l in views],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": n * n, "type": "VEC3",
             "min": [-10, -0.3, -10], "max": [10, 0.3, 10]},
            {"bufferView": 1, "componentType": 5126, "count": n * n, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5125, "count": len(idx), "type": "SCALAR"}],
    }
    if normal_map:
        doc["accessors"].append({"bufferView": 3, "componentType": 5126, "count": n * n, "type": "VEC2"})
        primitive = doc["meshes"][0]["primitives"][0]
        primitive["attributes"]["TEXCOORD_0"] = 3
        primitive["material"] = 0
        doc["materials"] = [{"normalTexture": {"index": 0}}]
        doc["textures"] = [{"source": 0}]
        doc["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(flat_normal_png()).decode()}]
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    blob += b"\0" * (-len(blob) % 4)
    total = 12 + 8 + len(js) + 8 + len(blob)
    with open(out, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, total))
        f.write(struct.pack("<II", len(js), 0x4E4F534A) + js)
        f.write(struct.pack("<II", len(blob), 0x004E4942) + blob)
    print(f"{out}: {side * side * 2} triangles, {n * n} vertices, {total / 2**20:.1f} MiB")


if __name__ == "__main__":
    main()
