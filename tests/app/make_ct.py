#!/usr/bin/env python3
"""Writes a synthetic 8-bit CT volume (raw + .mhd): a solid block (grey 200) pierced by a
cylindrical channel of radius 6 voxels along z (grey 30). Usage: make_ct.py OUTDIR"""
import os
import sys

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
n = 24
data = bytearray()
for z in range(n):
    for y in range(n):
        for x in range(n):
            inside = (x + 0.5 - 12) ** 2 + (y + 0.5 - 12) ** 2 < 36
            data.append(30 if inside else 200)
with open(os.path.join(out, "wall.raw"), "wb") as f:
    f.write(data)
with open(os.path.join(out, "wall.mhd"), "w") as f:
    f.write("ObjectType = Image\nNDims = 3\nDimSize = 24 24 24\nElementType = MET_UCHAR\n"
            "ElementSpacing = 0.01 0.01 0.01\nElementDataFile = wall.raw\n")
with open(os.path.join(out, "wall.nhdr"), "w") as f:
    f.write("NRRD0004\n# detached NRRD header for the same raw data\ntype: uchar\ndimension: 3\n"
            "sizes: 24 24 24\nspacings: 0.01 0.01 0.01\nencoding: raw\ndata file: wall.raw\n")
