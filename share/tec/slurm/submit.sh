#!/bin/sh
# A grid of share/tec/experiments on a Slurm cluster: one job array per level of the runs
# table, each waiting for the one before (afterok), then the collector (figures, tables,
# the results index). Prints the job ids; with --wait, returns when the collector has
# finished, with its exit status.
# Usage: submit.sh [--wait] [--cpus N] [--partition NAME] [--time LIMIT] GRID OUT
set -eu
here=$(cd "$(dirname "$0")" && pwd)
wait="" cpus=1 extra=""
while [ $# -gt 2 ]; do
  case $1 in
  --wait) wait=--wait; shift ;;
  --cpus) cpus=$2; shift 2 ;;
  --partition) extra="$extra --partition=$2"; shift 2 ;;
  --time) extra="$extra --time=$2"; shift 2 ;;
  *) echo "submit.sh: unknown option $1" >&2; exit 64 ;;
  esac
done
[ $# -eq 2 ] || { echo "usage: submit.sh [--wait] [--cpus N] [--partition NAME] [--time LIMIT] GRID OUT" >&2; exit 64; }
mkdir -p "$2/slurm/logs"
out=$(cd "$2" && pwd)
s="$out/slurm"
sh "$here/table.sh" "$1" "$out" > "$s/runs.tsv.tmp"
mv "$s/runs.tsv.tmp" "$s/runs.tsv"
rm -f "$s"/level-*.tsv
# Per level, in chunks of at most 1000 lines (Slurm's default MaxArraySize is 1001).
awk -F'\t' -v s="$s" '{ n[$2]++; f = sprintf("%s/level-%d.%03d.tsv", s, $2, int((n[$2] - 1) / 1000)); print > f }' "$s/runs.tsv"
common="--parsable --kill-on-invalid-dep=yes --cpus-per-task=$cpus$extra"
after=""
for level in $(cut -f2 "$s/runs.tsv" | sort -n -u); do
  [ "$level" -ge 9 ] && continue
  ids=""
  for f in "$s"/level-"$level".*.tsv; do
    n=$(wc -l < "$f")
    id=$(sbatch $common ${after:+--dependency=afterok$after} --array=1-"$n" --job-name="tec-L$level" \
      --output="$s/logs/%x-%A_%a.out" "$here/array.sbatch" "$f")
    echo "level $level: job $id ($n runs, $(basename "$f"))"
    ids="$ids:$id"
  done
  after=$ids
done
cat "$s"/level-9.*.tsv > "$s/collect.tsv" 2>/dev/null || : > "$s/collect.tsv"
id=$(sbatch $common $wait ${after:+--dependency=afterok$after} --job-name=tec-collect --output="$s/logs/%x-%j.out" \
  "$here/collect.sbatch" "$s/collect.tsv")
echo "collector: job $id"
