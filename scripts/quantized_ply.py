#!/usr/bin/env python3
"""Writes a mesh and a copy with quantized positions as binary PLY, for the
MeshLab cross-check of `pwmesh distance` (scripts/meshlab_crosscheck.sh).

usage: quantized_ply.py INPUT(.obj|.off) BITS OUT_ORIGINAL.ply OUT_QUANTIZED.ply

Only what the cross-check models need is read: OBJ `v` and `f` records
(polygons fan-triangulated, negative indices resolved), OFF with polygon
faces. Positions are rounded to float32 once, so both files hold exactly the
values pwmesh and MeshLab read. Quantization snaps every coordinate to a grid
of 2^BITS - 1 steps over a cube of the bounding box's longest side, anchored
at the box minimum (the Draco / glTF convention).
"""
import struct
import sys


def read_obj(path):
    verts, tris = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                verts.append(tuple(float(x) for x in parts[1:4]))
            elif parts[0] == "f":
                idx = []
                for p in parts[1:]:
                    i = int(p.split("/")[0])
                    idx.append(i - 1 if i > 0 else len(verts) + i)
                for k in range(1, len(idx) - 1):
                    tris.append((idx[0], idx[k], idx[k + 1]))
    return verts, tris


def read_off(path):
    with open(path) as f:
        tokens = [t for line in f for t in line.split("#")[0].split()]
    if not tokens[0].endswith("OFF"):
        raise SystemExit(f"{path}: not an OFF file")
    nv, nf = int(tokens[1]), int(tokens[2])
    pos = 4
    verts = []
    for _ in range(nv):
        verts.append(tuple(float(x) for x in tokens[pos:pos + 3]))
        pos += 3
    tris = []
    for _ in range(nf):
        n = int(tokens[pos])
        idx = [int(x) for x in tokens[pos + 1:pos + 1 + n]]
        pos += 1 + n
        for k in range(1, n - 1):
            tris.append((idx[0], idx[k], idx[k + 1]))
    return verts, tris


def to_float32(v):
    return struct.unpack("<f", struct.pack("<f", v))[0]


def quantize(verts, bits):
    lo = [min(v[a] for v in verts) for a in range(3)]
    hi = [max(v[a] for v in verts) for a in range(3)]
    side = max(hi[a] - lo[a] for a in range(3))
    step = side / ((1 << bits) - 1)
    return [tuple(to_float32(lo[a] + round((v[a] - lo[a]) / step) * step) for a in range(3)) for v in verts]


def write_ply(path, verts, tris):
    with open(path, "wb") as f:
        f.write(b"ply\nformat binary_little_endian 1.0\n")
        f.write(f"element vertex {len(verts)}\n".encode())
        f.write(b"property float x\nproperty float y\nproperty float z\n")
        f.write(f"element face {len(tris)}\n".encode())
        f.write(b"property list uchar int vertex_indices\nend_header\n")
        f.write(b"".join(struct.pack("<3f", *v) for v in verts))
        f.write(b"".join(struct.pack("<B3i", 3, *t) for t in tris))


def main():
    if len(sys.argv) != 5:
        raise SystemExit(__doc__)
    src, bits, out_orig, out_quant = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
    verts, tris = read_obj(src) if src.endswith(".obj") else read_off(src)
    verts = [tuple(to_float32(x) for x in v) for v in verts]
    write_ply(out_orig, verts, tris)
    write_ply(out_quant, quantize(verts, bits), tris)
    print(f"{src}: {len(verts)} vertices, {len(tris)} triangles")


if __name__ == "__main__":
    main()
