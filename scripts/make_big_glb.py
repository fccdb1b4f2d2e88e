#!/usr/bin/env python3
"""Writes a large glTF binary (.glb) for load and BVH-build measurements: a rippled grid of
about N triangles (POSITION, NORMAL, u32 indices) in one mesh. Python standard library only.

    scripts/make_big_glb.py out/big.glb 2000000
"""
import json
import math
import struct
import sys
from array import array


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: make_big_glb.py OUT.glb TRIANGLES")
    out, target = sys.argv[1], int(sys.argv[2])
    side = max(1, int(math.sqrt(target / 2)))  # side x side quads, two triangles each
    n = side + 1
    pos, nrm = array("f"), array("f")
    for j in range(n):
        for i in range(n):
            x, z = i / side * 20 - 10, j / side * 20 - 10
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
