#!/usr/bin/env python3
"""Writes Penumbra's Radiance RGBE (.hdr) test files: one good lat-long map for the CLI and
viewer tests (tests/data/env/gradient_32x16.hdr) and the damaged files of
tests/data/damaged-hdr/, each a few hundred bytes. Run from the repository root:

    python3 scripts/make_hdr_test_files.py

The output is deterministic; the committed files are this script's.
"""
import math
import os

HEADER = b"#?RADIANCE\n# written for Penumbra's tests\nFORMAT=32-bit_rle_rgbe\n\n"


def rgbe(r, g, b):
    """Round-to-nearest RGBE: the largest component's mantissa in [128, 255]."""
    m = max(r, g, b)
    if m < 1e-32:
        return bytes(4)
    e = math.frexp(m)[1]  # m = f 2^e, f in [0.5, 1)
    scale = 256.0 / 2.0**e
    if round(m * scale) > 255:
        e += 1
        scale /= 2
    return bytes([min(255, round(c * scale)) for c in (r, g, b)] + [e + 128])


def rle_plane(plane):
    """One component plane as Radiance runs (4 or more equal bytes) and literal dumps."""
    out, i, n = bytearray(), 0, len(plane)
    while i < n:
        run = 1
        while i + run < n and run < 127 and plane[i + run] == plane[i]:
            run += 1
        if run >= 4:
            out += bytes([128 + run, plane[i]])
            i += run
            continue
        start = i
        while i < n and i - start < 128:
            ahead = 1
            while i + ahead < n and ahead < 4 and plane[i + ahead] == plane[i]:
                ahead += 1
            if ahead >= 4:
                break
            i += 1
        out += bytes([i - start]) + bytes(plane[start:i])
    return bytes(out)


def rle_image(texels, width):
    out = bytearray()
    for row in range(len(texels) // width):
        line = texels[row * width:(row + 1) * width]
        out += bytes([2, 2, width >> 8, width & 255])
        for k in range(4):
            out += rle_plane(bytes(t[k] for t in line))
    return bytes(out)


def gradient(width, height):
    """A sky-like map: a bright band, a darker ground, a hot spot."""
    texels = []
    for y in range(height):
        for x in range(width):
            v = 1.0 - (y + 0.5) / height
            r, g, b = 0.2 + 0.8 * v, 0.3 + 0.6 * v, 0.5 + 0.5 * v
            if y >= height // 2:
                r, g, b = 0.15, 0.12, 0.1
            if (x, y) == (width // 4, height // 4):
                r, g, b = 40.0, 36.0, 30.0
            texels.append(rgbe(r, g, b))
    return texels


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def main():
    env = os.path.join("tests", "data", "env")
    damaged = os.path.join("tests", "data", "damaged-hdr")
    os.makedirs(damaged, exist_ok=True)
    w, h = 32, 16
    good = HEADER + b"-Y %d +X %d\n" % (h, w) + rle_image(gradient(w, h), w)
    write(os.path.join(env, "gradient_32x16.hdr"), good)

    header_end = good.index(b"\n-Y ") + 1
    pixels = good.index(b"+X 32\n") + len(b"+X 32\n")
    small = HEADER + b"-Y 4 +X 16\n"
    cases = {
        # The header stops in the middle of the FORMAT line.
        "truncated-header.hdr": good[:30],
        # The header is complete, the resolution line is not.
        "truncated-resolution.hdr": good[:header_end + 4],
        # Half the run-length encoded pixel data.
        "truncated-pixels.hdr": good[:pixels + (len(good) - pixels) // 2],
        # The last scanline ends inside a component plane: stb would read zero counts for ever.
        "truncated-last-scanline.hdr": good[:-3],
        # 10^16 texels claimed by a file of a few bytes.
        "absurd-size.hdr": HEADER + b"-Y 100000000 +X 100000000\n" + bytes(16),
        "negative-size.hdr": HEADER + b"-Y -16 +X 32\n" + bytes(16),
        # Binary garbage right after the magic line, and the magic run into garbage.
        "garbage-after-magic.hdr": b"#?RADIANCE\n" + bytes((i * 97 + 13) % 256 for i in range(200)),
        "garbage-in-magic.hdr": b"#?RADIANCE\xff\xfe\x00garbage\n" + good[len(b"#?RADIANCE\n"):],
        # No blank line: the header never closes.
        "unclosed-header.hdr": b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n-Y 4 +X 16\n" + bytes(64),
        "xyze-format.hdr": good.replace(b"32-bit_rle_rgbe", b"32-bit_rle_xyze"),
        "no-format.hdr": good.replace(b"FORMAT=32-bit_rle_rgbe\n", b""),
        "bottom-up.hdr": good.replace(b"-Y 16 +X 32", b"+Y 16 +X 32"),
        "crlf-header.hdr": good[:pixels].replace(b"\n", b"\r\n") + good[pixels:],
        # A run of 100 in a 16-texel scanline.
        "run-past-end.hdr": small + bytes([2, 2, 0, 16, 128 + 100, 7]) + bytes(64),
        # A scanline that says it is 15 texels wide in a 16-texel image.
        "wrong-scanline-width.hdr": small + bytes([2, 2, 0, 15]) + bytes(64),
        # Scanline 1 run-length encoded, scanline 2 flat.
        "mixed-scanlines.hdr": small + bytes([2, 2, 0, 16]) + bytes([16] + [1] * 16) * 4 + bytes([200, 1, 1, 130]) * 48,
        # Far more bytes than 4 x 16 texels can take.
        "oversized.hdr": small + bytes([2, 2, 0, 16]) + bytes([144, 1]) * 4 + bytes(4096),
    }
    for name, data in cases.items():
        write(os.path.join(damaged, name), data)


if __name__ == "__main__":
    main()
