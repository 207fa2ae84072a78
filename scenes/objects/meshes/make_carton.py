#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes carton.obj, carton.mtl and carton.png: a gable-top drinks carton (70 x 70 x 200 mm,
coordinates in millimetres, z up, bottom at z = 0) with a printed-label texture. Pure standard
library, deterministic (fixed seed), so the committed files can be regenerated and diffed."""
import os
import random
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
W = H = 1024  # texture size; the walls get ~3.7 texels per mm


def write_png(path, width, height, rows):
    raw = b"".join(b"\x00" + bytes(r) for r in rows)

    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def texture():
    rng = random.Random(20261212)
    img = [[(244, 241, 232)] * W for _ in range(H)]

    def rect(x0, y0, x1, y1, col):
        for y in range(max(0, int(y0)), min(H, int(y1))):
            row = img[y]
            for x in range(max(0, int(x0)), min(W, int(x1))):
                row[x] = col

    # Walls occupy rows 358..1023 (v from 0.35 down to 1); the roof the rows above.
    rect(0, 420, W, 520, (30, 90, 170))          # blue band around the carton
    rect(0, 880, W, 1024, (40, 140, 70))         # green foot
    rect(0, 0, W, 150, (30, 90, 170))            # roof slopes
    for wall in range(4):
        x0 = wall * 256
        rect(x0 + 40, 560, x0 + 216, 700, (230, 200, 40))   # yellow panel
        rect(x0 + 70, 590, x0 + 186, 670, (200, 40, 40))    # red logo block
    # Rows of text-like glyphs (3x5 cells), dark on light and light on dark.
    y = 160
    while y < H - 20:
        font = rng.choice([9, 11, 11, 14, 18])
        x = rng.randint(4, 30)
        end = rng.randint(W // 2, W - 4)
        while x < end:
            for _ in range(rng.randint(2, 7)):
                if x + font * 0.62 >= end:
                    break
                bg = img[min(H - 1, y + font // 2)][min(W - 1, x)]
                ink = (20, 20, 24) if sum(bg) > 300 else (240, 240, 235)
                bits = rng.getrandbits(15) | 0x4925 if rng.random() < 0.2 else rng.getrandbits(15)
                cw, ch = font * 0.62 / 3, font / 5
                for cell in range(15):
                    if bits & (1 << cell):
                        cx, cy = x + (cell % 3) * cw, y + (cell // 3) * ch
                        rect(cx, cy, cx + max(1, cw), cy + max(1, ch), ink)
                x += int(font * 0.62 + font * 0.16) + 1
            x += int(font * 0.6)
        y += int(font * 1.45)
    return [[c for px in row for c in px] for row in img]


def mesh():
    h, peak, a = 170.0, 200.0, 35.0
    A, B, C, D = (-a, -a, 0), (a, -a, 0), (a, a, 0), (-a, a, 0)
    A2, B2, C2, D2 = (-a, -a, h), (a, -a, h), (a, a, h), (-a, a, h)
    R1, R2 = (-a, 0, peak), (a, 0, peak)
    s = (peak - h) / (((peak - h) ** 2 + a * a) ** 0.5)
    c = a / (((peak - h) ** 2 + a * a) ** 0.5)
    # (corners counter-clockwise from outside, normal, uv corners with v = 0 at the top row)
    faces = [
        ([A, B, B2, A2], (0, -1, 0), [(0.00, 1), (0.25, 1), (0.25, 0.35), (0.00, 0.35)]),
        ([B, C, C2, B2], (1, 0, 0), [(0.25, 1), (0.50, 1), (0.50, 0.35), (0.25, 0.35)]),
        ([C, D, D2, C2], (0, 1, 0), [(0.50, 1), (0.75, 1), (0.75, 0.35), (0.50, 0.35)]),
        ([D, A, A2, D2], (-1, 0, 0), [(0.75, 1), (1.00, 1), (1.00, 0.35), (0.75, 0.35)]),
        ([A2, B2, R2, R1], (0, -c, s), [(0.0, 0.14), (0.25, 0.14), (0.25, 0.0), (0.0, 0.0)]),
        ([C2, D2, R1, R2], (0, c, s), [(0.25, 0.14), (0.5, 0.14), (0.5, 0.0), (0.25, 0.0)]),
        ([B2, C2, R2], (1, 0, 0), [(0.5, 0.3), (0.75, 0.3), (0.625, 0.16)]),
        ([D2, A2, R1], (-1, 0, 0), [(0.75, 0.3), (1.0, 0.3), (0.875, 0.16)]),
        ([A, D, C, B], (0, 0, -1), [(0.0, 0.34), (0.0, 0.16), (0.25, 0.16), (0.25, 0.34)]),
    ]
    lines = ["# gable-top carton, millimetres, z up (written by make_carton.py)",
             "mtllib carton.mtl", "o carton", "usemtl carton_print"]
    vi = vt = vn = 0
    body = []
    for corners, normal, uvs in faces:
        for p in corners:
            lines.append("v %.4f %.4f %.4f" % p)
        for u, v in uvs:
            lines.append("vt %.5f %.5f" % (u, 1.0 - v))  # OBJ's v runs upwards
        lines.append("vn %.6f %.6f %.6f" % normal)
        vn += 1
        idx = ["%d/%d/%d" % (vi + k + 1, vt + k + 1, vn) for k in range(len(corners))]
        body.append("f " + " ".join(idx))
        vi += len(corners)
        vt += len(corners)
    return "\n".join(lines + body) + "\n"


def main():
    with open(os.path.join(HERE, "carton.obj"), "w") as f:
        f.write(mesh())
    with open(os.path.join(HERE, "carton.mtl"), "w") as f:
        f.write("newmtl carton_print\nKd 1.0 1.0 1.0\nKs 0.05 0.05 0.05\nNs 30\n"
                "map_Kd carton.png\n")
    write_png(os.path.join(HERE, "carton.png"), W, H, texture())


if __name__ == "__main__":
    main()
