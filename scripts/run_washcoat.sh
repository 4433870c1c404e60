#!/usr/bin/env bash
# Builds HFDIB-VDB and runs a washcoating scene into ./out/washcoat_SECTION (docs/WASHCOAT.md):
# alumina slurry (d50 = 3 um) pushed through a 20 um slice of a synthetic filter-wall section
# made by `hfdib synthwall` and `hfdib ct2vdb`; on 2 cores about 7 minutes (open) or 15 (closed:
# the skin's fine pores shorten the step) after the build.
#   scripts/run_washcoat.sh [open|closed] [extra `hfdib run` options]
# open: a large pore through the wall; closed: the same pore capped by a skin whose pores pass
# the carrier but not the particles.
set -euo pipefail
cd "$(dirname "$0")/.."
SECTION=open
if [ $# -gt 0 ] && { [ "$1" = open ] || [ "$1" = closed ]; }; then SECTION=$1; shift; fi
./scripts/build.sh
B=build/apps/hfdib/hfdib
W=out/washcoat_wall
mkdir -p $W
SKIN=()
if [ "$SECTION" = closed ]; then SKIN=(--skin 4e-6 --skin-pore-size 2e-6); fi
$B synthwall -o $W/$SECTION.tif --section $SECTION --voxels 48 48 48 --voxel-size 0.5e-6 \
  --porosity 0.5 --pore-size 8e-6 --thickness 20e-6 --channel 0 --large-pore 10e-6 "${SKIN[@]}"
$B ct2vdb $W/$SECTION.tif -o $W/$SECTION.vdb --voxel-size 0.5e-6 --half-width 8
$B run assets/cases/washcoat/${SECTION}_section_ci.toml -o out/washcoat_$SECTION \
  --set "washcoat.wall_file=\"$PWD/$W/$SECTION.vdb\"" "$@"
# The charts need Debian's python3-matplotlib (not needed by the build or the tests).
if ! /usr/bin/python3 -c "import matplotlib" 2>/dev/null && [ "$(id -u)" -eq 0 ]; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends python3-matplotlib \
    > /dev/null 2>&1 || true
fi
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  /usr/bin/python3 scripts/plot_washcoat.py out/washcoat_$SECTION
else
  echo "charts skipped: install python3-matplotlib for scripts/plot_washcoat.py"
fi
