#!/usr/bin/env bash
# Checkpoint and restart of one run kind through the binary, bit for bit:
#   straight: N steps;  split: N/2 steps, then --restart on to N (the latest checkpoint).
# Every output the two runs write (series, bodies, snapshots, fields, summaries) must be equal
# byte for byte (compare_runs.sh).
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
if ! result=$("$(dirname "$0")/compare_runs.sh" "$a" "$b" "$name"); then echo "$result"; exit 1; fi
echo "PASS: $name, $result after $half + $((steps - half)) steps"
