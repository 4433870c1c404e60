#!/usr/bin/env bash
# Compares the outputs of two run folders of the same case byte for byte (an OpenVDB file's
# header UUID and a summary's wall-clock seconds aside); the log, the resolved case (they name
# the runs' own options) and the checkpoints are left out. Usage: compare_runs.sh A B NAME
set -euo pipefail
a=$1 b=$2 name=$3
compared=0
for f in "$a"/*; do
  base=$(basename "$f")
  case $base in run.log|case.resolved.toml|checkpoint_*.h5) continue ;; esac
  if [[ $base == *.json ]]; then  # the wall-clock seconds differ, nothing else may
    cmp <(grep -v wall_seconds "$f") <(grep -v wall_seconds "$b/$base") ||
      { echo "FAIL: $base differs after the restart"; exit 1; }
  else
    skip=0  # an OpenVDB file's header carries a random UUID (bytes 22-57): the rest must match
    [[ $base == *.vdb ]] && skip=57
    cmp -i $skip "$f" "$b/$base" || { echo "FAIL: $base differs after the restart"; exit 1; }
  fi
  compared=$((compared + 1))
done
# The split run keeps its midway checkpoint besides; no other file may be new.
extra=$(comm -13 <(ls "$a") <(ls "$b") | grep -v '^checkpoint_' | tr '\n' ' ' || true)
[ -z "$extra" ] || { echo "FAIL: the split run has files the straight one has not: $extra"; exit 1; }
echo "$compared files equal byte for byte"
