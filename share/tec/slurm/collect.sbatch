#!/bin/sh
#SBATCH --job-name=tec-collect
# The collector: every figure, table and the results index of a sweep (the runs table's level-9
# lines), after all runs have ended, failed or been cancelled (afterany). A figure whose inputs
# are missing is skipped and named; every run whose output is missing is listed in
# failed.tsv beside the table (its six fields), and the collector then exits 1.
# Usage: sbatch collect.sbatch COLLECT.tsv RUNS.tsv
set -eu
collect=$1 runs=$2
threads=${SLURM_CPUS_PER_TASK:-1}
failed="$(dirname "$runs")/failed.tsv"
awk -F'\t' '$2 < 9' "$runs" | while IFS= read -r line; do
  [ -e "$(printf '%s\n' "$line" | cut -f3)" ] || printf '%s\n' "$line"
done > "$failed.tmp"
mv "$failed.tmp" "$failed"
status=0
while IFS= read -r line; do
  target=$(printf '%s\n' "$line" | cut -f3)
  missing=0
  for p in $(printf '%s\n' "$line" | cut -f4); do [ -e "$p" ] || missing=$((missing + 1)); done
  if [ $missing -gt 0 ]; then
    echo "collect: skipped $target: $missing inputs missing (failed or cancelled runs: $failed)" >&2
    status=1
    continue
  fi
  command=$(printf '%s\n' "$line" | cut -f5 | sed "s/@THREADS@/$threads/g")
  mkdir -p "$(dirname "$target")"
  echo "$command"
  sh -c "$command" < /dev/null || { echo "collect: failed: $target" >&2; status=1; }
done < "$collect"
n=$(wc -l < "$failed")
if [ "$n" -gt 0 ]; then
  echo "collect: $n runs have no output (listed in $failed):" >&2
  cut -f3 "$failed" | head -n 20 >&2
  status=1
fi
exit $status
