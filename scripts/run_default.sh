#!/usr/bin/env bash
# Installs the Debian packages, builds HFDIB-VDB and runs the default scene: washcoating, alumina
# slurry pushed through a synthetic open filter-wall section, into ./out/washcoat_open
# (scripts/run_washcoat.sh, docs/WASHCOAT.md).
set -euo pipefail
cd "$(dirname "$0")/.."
exec ./scripts/run_washcoat.sh open "$@"
