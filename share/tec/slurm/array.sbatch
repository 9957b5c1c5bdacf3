#!/bin/sh
#SBATCH --job-name=tec-run
# One line of a runs table (table.sh), the array task's: runs its command unless its target
# is already there (a resubmitted sweep resumes), with --threads from SLURM_CPUS_PER_TASK and a
# progress line a minute in the job's log (TEC_PROGRESS).
# Usage: sbatch --array=1-N array.sbatch TABLE.tsv
set -eu
table=$1
: "${SLURM_ARRAY_TASK_ID:?array.sbatch runs as an array task (sbatch --array)}"
line=$(sed -n "${SLURM_ARRAY_TASK_ID}p" "$table")
[ -n "$line" ] || { echo "$table: no line $SLURM_ARRAY_TASK_ID" >&2; exit 64; }
target=$(printf '%s\n' "$line" | cut -f3)
command=$(printf '%s\n' "$line" | cut -f5 | sed "s/@THREADS@/${SLURM_CPUS_PER_TASK:-1}/g")
if [ -e "$target" ]; then
  echo "$target: already there"
  exit 0
fi
mkdir -p "$(dirname "$target")"
# The job's log shows how far a long run is (a line a minute); TEC_PROGRESS=0 turns it off.
TEC_PROGRESS=${TEC_PROGRESS-60}
export TEC_PROGRESS
echo "$command"
exec sh -c "$command"
