#!/usr/bin/env bash
# Checkpoint and restart of one run kind through the binary, bit for bit:
#   straight: N steps;  split: N/2 steps, then --restart on to N (the latest checkpoint).
# Every output the two runs write (series, bodies, snapshots, fields, summaries) must be equal
# byte for byte; the log and the resolved case (they name the run's own options) are left out.
# Usage: check_restart.sh HFDIB OUTDIR NAME CASE STEPS [--set key=value ...]
set -euo pipefail
bin=$1 out=$2 name=$3 case=$4 steps=$5
shift 5
half=$((steps / 2))
a=$out/${name}_straight b=$out/${name}_split
rm -rf "$a" "$b"
"$bin" run "$case" -o "$a" --threads 1 --log quiet "$@" --set time.max_steps=$steps
"$bin" run "$case" -o "$b" --threads 1 --log quiet "$@" --set time.max_steps=$half
ls "$b"/checkpoint_*.h5 > /dev/null
"$bin" run "$case" -o "$b" --threads 1 "$@" --set time.max_steps=$steps --restart \
  > "$out/${name}_restart.log" 2>&1
grep -q "restarted from .*checkpoint_0*$half.h5 at step $half" "$out/${name}_restart.log"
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
echo "PASS: $name, $compared files equal byte for byte after $half + $((steps - half)) steps"
