#!/usr/bin/env bash
# The harness must fail, and say where, when an output differs from its golden file.
set -uo pipefail
bin=$1 out=$2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$root/testdata/golden/synth_torus.csv" "$tmp/"
# Perturb one coordinate of the fourth point (line 5: the header is line 1).
awk -F, 'NR == 5 { $1 = $1 + 0.001 } { print }' OFS=, "$root/testdata/golden/synth_torus.csv" > "$tmp/synth_torus.csv"
msg=$(TEC_GOLDEN_DIR=$tmp bash "$here/run.sh" check synth_torus_csv "$bin" "$out" 2>&1)
status=$?
[ "$status" -eq 1 ] || { echo "selftest: expected exit 1, got $status: $msg"; exit 1; }
case $msg in
  *"points: 1 of 891 values differ; worst at [3,0]"*) echo "selftest: the harness reported: $msg" ;;
  *) echo "selftest: unexpected report: $msg"; exit 1 ;;
esac
