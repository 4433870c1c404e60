#!/usr/bin/env bash
# Builds HFDIB-VDB and runs the washcoating scene: a synthetic open filter-wall section (20 um
# slice, made by `hfdib synthwall` and `hfdib ct2vdb`) with alumina slurry (d50 = 3 um) pushed
# through it, into ./out/washcoat_open (docs/WASHCOAT.md); about 12 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
B=build/apps/hfdib/hfdib
mkdir -p out/washcoat_wall
$B synthwall -o out/washcoat_wall/open.tif --section open --voxels 48 48 48 --voxel-size 0.5e-6 \
  --porosity 0.5 --pore-size 8e-6 --thickness 20e-6 --channel 0 --large-pore 10e-6
$B ct2vdb out/washcoat_wall/open.tif -o out/washcoat_wall/open.vdb --voxel-size 0.5e-6 \
  --half-width 8 --no-psd
$B run assets/cases/washcoat/open_section_ci.toml -o out/washcoat_open \
  --set "washcoat.wall_file=\"$PWD/out/washcoat_wall/open.vdb\"" "$@"
# The charts need Debian's python3-matplotlib (not needed by the build or the tests).
if ! /usr/bin/python3 -c "import matplotlib" 2>/dev/null && [ "$(id -u)" -eq 0 ]; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends python3-matplotlib \
    > /dev/null 2>&1 || true
fi
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  /usr/bin/python3 scripts/plot_washcoat.py out/washcoat_open
else
  echo "charts skipped: install python3-matplotlib for scripts/plot_washcoat.py"
fi
