#!/usr/bin/env python3
"""Writes a synthetic 8-bit CT volume (raw + .mhd): a solid block (grey 200) pierced by a
cylindrical channel of radius 6 voxels along z (grey 30), the same data behind every header
layout the reader supports (.mhd with HeaderSize or zlib data, .mha with LOCAL data, .nhdr raw and
gzip), and headers it must refuse (bad_*.mhd). Usage: make_ct.py OUTDIR"""
import gzip
import os
import sys
import zlib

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


def write(name, content):
    mode = "wb" if isinstance(content, bytes) else "w"
    with open(os.path.join(out, name), mode) as f:
        f.write(content)


head = "ObjectType = Image\nNDims = 3\nDimSize = 24 24 24\nElementType = MET_UCHAR\n" \
       "ElementSpacing = 0.01 0.01 0.01\n"
junk = bytes(range(64))
write("wall_junk.raw", junk + bytes(data))
write("wall_headersize.mhd", head + "HeaderSize = 64\nElementDataFile = wall_junk.raw\n")
write("wall_tail.mhd", head + "HeaderSize = -1\nElementDataFile = wall_junk.raw\n")
packed = zlib.compress(bytes(data), 9)
write("wall.zraw", packed)
write("wall_zlib.mhd", head + "CompressedData = True\nCompressedDataSize = %d\n"
      "ElementDataFile = wall.zraw\n" % len(packed))
write("wall_local.mha", (head + "ElementDataFile = LOCAL\n").encode() + bytes(data))
write("wall.raw.gz", gzip.compress(bytes(data)))
write("wall_gzip.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 24 24 24\n"
      "spacings: 0.01 0.01 0.01\nencoding: gzip\ndata file: wall.raw.gz\n")
# Refused: each names its key.
write("wall_cut.zraw", packed[: len(packed) // 2])
write("bad_truncated_zlib.mhd", head + "CompressedData = True\nElementDataFile = wall_cut.zraw\n")
write("bad_channels.mhd", head + "ElementNumberOfChannels = 3\nElementDataFile = wall.raw\n")
write("bad_rotated.mhd", head + "TransformMatrix = 0 1 0 1 0 0 0 0 1\nElementDataFile = wall.raw\n")
write("bad_fractional.mhd", head.replace("24 24 24", "24 24 23.5") + "ElementDataFile = wall.raw\n")
write("bad_no_headersize.mhd", head + "ElementDataFile = wall_junk.raw\n")
write("bad_text.mhd", head + "BinaryData = False\nElementDataFile = wall.raw\n")
