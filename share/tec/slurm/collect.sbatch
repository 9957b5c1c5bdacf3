#!/bin/sh
#SBATCH --job-name=tec-collect
# The collector: every figure, table and the results index of a sweep (the table's last
# level), after all runs. Usage: sbatch collect.sbatch LEVEL9.tsv
set -eu
table=$1
threads=${SLURM_CPUS_PER_TASK:-1}
status=0
while IFS= read -r line; do
  target=$(printf '%s\n' "$line" | cut -f3)
  command=$(printf '%s\n' "$line" | cut -f5 | sed "s/@THREADS@/$threads/g")
  mkdir -p "$(dirname "$target")"
  echo "$command"
  sh -c "$command" || { echo "collect: failed: $target" >&2; status=1; }
done < "$table"
exit $status
