#!/usr/bin/env bash
# Faults through the binary (a tiny cavity on 32 x 32 x 16 cells):
#   term: SIGTERM in the middle of a run: it finishes the step, writes a checkpoint and the
#         outputs and exits 5; a restart then ends as a run that never stopped (byte for byte).
#   kill: SIGKILL in the middle of a run that checkpoints every step (so most likely while one
#         is written): the latest checkpoint is whole, and a restart ends as above.
#   full: an output folder on a full file system (a 300 kB tmpfs): exit 4 naming the file, and
#         no temporary file left behind. Skipped (exit 77) where tmpfs cannot be mounted.
# Usage: check_faults.sh HFDIB OUTDIR CASE MODE
set -uo pipefail
bin=$1 out=$2 case=$3 mode=$4
here=$(dirname "$0")
grid=(--set domain.cells=[32,32,16] --set domain.size=[1,1,0.5] --set output.fields_interval=0.02)
steps=300
a=$out/fault_${mode}_straight b=$out/fault_${mode}_split
rm -rf "$a" "$b"
case $mode in
  term|kill)
    "$bin" run "$case" -o "$a" --threads 1 --log quiet "${grid[@]}" --set time.max_steps=$steps || exit 1
    extra=()
    [ "$mode" = kill ] && extra=(--set output.checkpoint_every=1)
    "$bin" run "$case" -o "$b" --threads 1 "${grid[@]}" "${extra[@]}" --set time.max_steps=$steps \
      > "$out/fault_${mode}.log" 2>&1 &
    pid=$!
    for _ in $(seq 100); do  # until the run is under way (its first checkpoints or rows)
      [ -s "$b/series.csv" ] && [ "$(wc -l < "$b/series.csv")" -gt 20 ] && break
      sleep 0.05
    done
    kill -s "$( [ "$mode" = term ] && echo TERM || echo KILL )" $pid
    wait $pid
    rc=$?
    if [ "$mode" = term ]; then
      [ $rc -eq 5 ] || { echo "FAIL: exit code $rc after SIGTERM (expected 5)"; exit 1; }
      grep -q "stopped by signal 15 (SIGTERM) after step" "$out/fault_term.log" ||
        { echo "FAIL: no 'stopped by signal' line"; exit 1; }
    else
      [ $rc -eq 137 ] || { echo "FAIL: the run ended (exit $rc) before SIGKILL came"; exit 1; }
    fi
    stopped=$(ls "$b"/checkpoint_*.h5 | tail -1)
    "$bin" run "$case" -o "$b" --threads 1 "${grid[@]}" --set time.max_steps=$steps --restart \
      > "$out/fault_${mode}_restart.log" 2>&1 || { echo "FAIL: the restart failed"; tail -3 "$out/fault_${mode}_restart.log"; exit 1; }
    rm -f "$b"/*.tmp
    if ! result=$("$here/compare_runs.sh" "$a" "$b" "fault_$mode"); then echo "$result"; exit 1; fi
    echo "PASS: $mode, restarted from $(basename "$stopped"): $result"
    ;;
  full)
    mnt=$out/fault_full_mnt
    mkdir -p "$mnt"
    mountpoint -q "$mnt" || mount -t tmpfs -o size=300k tmpfs "$mnt" 2> /dev/null ||
      { echo "SKIP: cannot mount a tmpfs"; exit 77; }
    "$bin" run "$case" -o "$mnt/out" --threads 1 "${grid[@]}" --set time.max_steps=50 \
      > "$out/fault_full.log" 2>&1
    rc=$?
    left=$(ls "$mnt/out" | grep '\.tmp$' || true)
    umount "$mnt"
    [ $rc -eq 4 ] || { echo "FAIL: exit code $rc on a full disk (expected 4)"; exit 1; }
    grep -Eq "error .*'$mnt/out/[^']+'" "$out/fault_full.log" ||
      { echo "FAIL: the error does not name the file"; exit 1; }
    [ -z "$left" ] || { echo "FAIL: temporary files left: $left"; exit 1; }
    echo "PASS: full disk: exit 4 naming the file, nothing half-written"
    ;;
esac
