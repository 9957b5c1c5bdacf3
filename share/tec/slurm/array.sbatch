#!/bin/sh
#SBATCH --job-name=tec-run
# One task of a job array planned by submit.sh: the lines of JOB.tsv whose first field is this
# task's number (one run, or several short ones packed), each run unless its target is already
# there, with --threads from SLURM_CPUS_PER_TASK and a progress line a minute in the job's log
# (TEC_PROGRESS). A failing run does not stop the others of the task; the task fails if any
# did, so that Slurm cancels what depends on it.
# Usage: sbatch --array=1-N array.sbatch JOB.tsv
set -eu
table=$1
: "${SLURM_ARRAY_TASK_ID:?array.sbatch runs as an array task (sbatch --array)}"
TEC_PROGRESS=${TEC_PROGRESS-60}
export TEC_PROGRESS
status=0 ran=0
# The task's lines (fields by cut: read would merge the empty PREREQUISITES of a first step).
lines=$(mktemp "${TMPDIR:-/tmp}/tec-task.XXXXXX")
trap 'rm -f "$lines"' EXIT
awk -F'\t' -v t="$SLURM_ARRAY_TASK_ID" '$1 == t' "$table" > "$lines"
while IFS= read -r line; do
  ran=$((ran + 1))
  target=$(printf '%s\n' "$line" | cut -f4)
  if [ -e "$target" ]; then
    echo "$target: already there"
    continue
  fi
  mkdir -p "$(dirname "$target")"
  command=$(printf '%s\n' "$line" | cut -f6 | sed "s/@THREADS@/${SLURM_CPUS_PER_TASK:-1}/g")
  echo "$command"
  if sh -c "$command" < /dev/null; then :; else
    echo "tec-run: failed ($?): $target" >&2
    status=1
  fi
done < "$lines"
[ "$ran" -gt 0 ] || { echo "$table: no lines for task $SLURM_ARRAY_TASK_ID" >&2; exit 64; }
echo "task $SLURM_ARRAY_TASK_ID: $ran lines"
exit $status
