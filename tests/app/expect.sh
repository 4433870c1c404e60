#!/usr/bin/env bash
# expect.sh CODE REGEX OUTDIR BINARY ARGS...: runs BINARY (ARGS with @OUT@ replaced by OUTDIR),
# checks its exit code and that its output matches REGEX. For failing runs it also checks that
# nothing half-written (*.tmp) was left in OUTDIR.
set -u
code=$1; regex=$2; out=$3; shift 3
rm -rf "$out"
args=()
for a in "$@"; do args+=("${a//@OUT@/$out}"); done
output=$("${args[@]}" 2>&1); rc=$?
echo "$output" | tail -n 20
echo "exit code: $rc (expected $code)"
if [ "$rc" -ne "$code" ]; then echo "FAIL: exit code"; exit 1; fi
if ! echo "$output" | grep -Eq -- "$regex"; then echo "FAIL: output does not match: $regex"; exit 1; fi
if [ -d "$out" ] && find "$out" -name '*.tmp' | grep -q .; then echo "FAIL: temporary files left"; exit 1; fi
if [ "$code" -eq 2 ] && [ -d "$out" ]; then echo "FAIL: a rejected case wrote $out"; exit 1; fi
echo PASS
