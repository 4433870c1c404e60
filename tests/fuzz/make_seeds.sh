#!/usr/bin/env bash
# Writes the seed inputs of the fuzz corpora (tests/fuzz/corpus/TARGET/seed_*), from the
# project's own small files. Usage: make_seeds.sh HFDIB_BINARY
set -euo pipefail
bin=$1
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
c=$here/corpus
tmp=$(mktemp -d)
mkdir -p $c/case $c/ct $c/mesh $c/vdb $c/checkpoint
for f in "$root"/tests/app/cases/*.toml; do cp "$f" "$c/case/seed_$(basename "$f" .toml)"; done
cp "$root/assets/cases/fluid/cavity_re100.toml" "$c/case/seed_cavity_re100"
# CT: a byte picks the format (0 TIFF, 1 .mhd, 2 .nhdr, 3 .mha), then the file; the detached
# headers' data file is the fuzz target's own volume.raw (8 x 8 x 8, 16 bit).
printf 'NDims = 3\nDimSize = 8 8 8\nElementType = MET_USHORT\nElementSpacing = 0.001 0.001 0.001\nElementByteOrderMSB = False\nElementDataFile = volume.raw\n' > $tmp/h.mhd
{ printf '\x01'; cat $tmp/h.mhd; } > $c/ct/seed_mhd
printf 'NRRD0004\ntype: ushort\ndimension: 3\nsizes: 8 8 8\nspacings: 1e-6 1e-6 1e-6\nencoding: raw\nendian: little\ndata file: volume.raw\n' > $tmp/h.nhdr
{ printf '\x02'; cat $tmp/h.nhdr; } > $c/ct/seed_nhdr
/usr/bin/python3 - "$c/ct" <<'PY'
import sys, zlib
head = (b"ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementType = MET_UCHAR\n"
        b"ElementSpacing = 0.001 0.001 0.001\n")
data = bytes((x * 37 + y * 11 + z * 5) % 256 for z in range(8) for y in range(8) for x in range(8))
out = sys.argv[1]
open(out + "/seed_mha_raw", "wb").write(b"\x03" + head + b"ElementDataFile = LOCAL\n" + data)
open(out + "/seed_mha_zlib", "wb").write(b"\x03" + head + b"CompressedData = True\n"
                                         b"ElementDataFile = LOCAL\n" + zlib.compress(data))
open(out + "/seed_mhd_headersize", "wb").write(
    b"\x01" + head.replace(b"MET_UCHAR", b"MET_USHORT") + b"HeaderSize = 24\nElementDataFile = volume.raw\n")
PY
"$bin" synthwall -o $tmp/wall.tif --voxels 16 16 8 --porosity 0.4 --pore-size 4e-6 --voxel-size 1e-6 > /dev/null 2>&1 ||
  "$bin" synthwall -o $tmp/wall.tif > /dev/null 2>&1 || true
if [ -f $tmp/wall.tif ] && [ "$(stat -c %s $tmp/wall.tif)" -lt 65536 ]; then
  { printf '\x00'; cat $tmp/wall.tif; } > $c/ct/seed_tif
fi
# Meshes: a byte picks the format (odd: OBJ, even: STL).
{ printf '\x01'; cat "$root/tests/app/cases/cube_mm.obj"; } > $c/mesh/seed_obj
{ printf '\x00'; printf 'solid t\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\nfacet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\nfacet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\nfacet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid t\n'; } > $c/mesh/seed_stl
# A level set (.vdb) and a checkpoint from tiny runs of the binary.
/usr/bin/python3 "$root/tests/app/make_ct.py" $tmp/ct > /dev/null
"$bin" ct2vdb $tmp/ct/wall.mhd -o $tmp/wall.vdb > /dev/null 2>&1
cp $tmp/wall.vdb $c/vdb/seed_wall
"$bin" run "$root/tests/app/cases/tiny_cavity.toml" -o $tmp/run --log quiet \
  --set domain.cells=[4,4,4] --set domain.size=[1,1,1] --set time.max_steps=2
cp $tmp/run/checkpoint_00000002.h5 $c/checkpoint/seed_fluid
rm -rf $tmp
ls -la $c/*
