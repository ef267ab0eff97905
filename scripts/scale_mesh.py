#!/usr/bin/env python3
"""Writes a large closed test mesh as OFF: a UV sphere with a smooth bump and a
little noise, each grid quad split along a random diagonal (fixed seed, so the
same file every run). For measuring the encoder and decoder beyond the shared
models' 100k triangles.

  scripts/scale_mesh.py OUT.off [RINGS]    # RINGS=700: 978,602 vertices, 1,957,200 triangles
"""
import math
import random
import sys


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    rings = int(sys.argv[2]) if len(sys.argv) > 2 else 700
    segments = 2 * rings
    rng = random.Random(1)
    vertices, faces = [], []
    for i in range(1, rings):
        theta = math.pi * i / rings
        for j in range(segments):
            phi = 2 * math.pi * j / segments
            r = 1 + 0.02 * math.sin(7 * theta) * math.cos(5 * phi) + 0.003 * rng.random()
            vertices.append((r * math.sin(theta) * math.cos(phi), r * math.sin(theta) * math.sin(phi), r * math.cos(theta)))
    north, south = len(vertices), len(vertices) + 1
    vertices += [(0, 0, 1), (0, 0, -1)]
    for i in range(rings - 2):
        for j in range(segments):
            a, b = i * segments + j, i * segments + (j + 1) % segments
            c, d = a + segments, b + segments
            faces += [(a, c, b), (b, c, d)] if rng.random() < 0.5 else [(a, c, d), (a, d, b)]
    last = (rings - 2) * segments
    for j in range(segments):
        faces.append((north, j, (j + 1) % segments))
        faces.append((south, last + (j + 1) % segments, last + j))
    with open(out, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(vertices), len(faces)))
        f.writelines("%.6f %.6f %.6f\n" % v for v in vertices)
        f.writelines("3 %d %d %d\n" % t for t in faces)
    print("%s: %d vertices, %d triangles" % (out, len(vertices), len(faces)))


if __name__ == "__main__":
    main()
