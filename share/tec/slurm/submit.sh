#!/bin/sh
# A grid of share/tec/experiments (or any runs table) on a Slurm cluster. Only the runs whose
# outputs are missing are submitted, as job arrays that follow the run graph: a run waits for
# the tasks that make its inputs (afterok on those array tasks) and for nothing else; short runs
# that nothing else reads are packed several to a task; each array asks for the memory, time and
# CPUs its class needs (share/tec/slurm/resources.tsv, measured; overridable). A failed run
# cancels only what depends on it; the collector runs after everything (afterany), draws what
# it can and lists what is missing in OUT/slurm/failed.tsv. Prints the sbatch lines' job ids,
# or with --dry-run the sbatch lines themselves.
#
# Usage: submit.sh [options] GRID OUT        (GRID: tiny | quick | full)
#        submit.sh [options] --table FILE OUT (a runs table of your own: runs.sh's six fields)
# Options:
#   --dry-run                 print the sbatch lines, submit nothing
#   --wait                    return when the collector has finished, with its exit status
#   --account A, --partition P, --qos Q   passed to every sbatch
#   --cpus N                  CPUs per task for every class (default: the table's)
#   --class-cpus C=N,...  --class-mem C=MB,...  --class-time C=MIN,...   per-class overrides
#   --resources FILE          the resources table (default: resources.tsv beside this script)
#   --mem-margin F (1.5)  --time-margin F (3)  --min-time MIN (10)
#   --pack SECONDS (120)      target estimated work of a packed task
#   --max-array N (1000)      tasks per array (Slurm's default MaxArraySize is 1001)
#   --no-exclusive            timing runs share nodes (default: --exclusive, so timings are clean)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
usage="usage: submit.sh [--dry-run] [--wait] [--account A] [--partition P] [--qos Q] [--cpus N] [--class-cpus C=N,..] [--class-mem C=MB,..] [--class-time C=MIN,..] [--resources FILE] [--mem-margin F] [--time-margin F] [--min-time MIN] [--pack S] [--max-array N] [--no-exclusive] (GRID | --table FILE) OUT"
dry=no wait="" cpus="" class_cpus="" class_mem="" class_time="" resources="$here/resources.tsv"
mem_margin=1.5 time_margin=3 min_time=10 pack=120 max_array=1000 exclusive=yes table="" pass=""
need() { [ $# -ge 2 ] || { echo "submit.sh: $1 needs a value" >&2; exit 64; }; }
while [ $# -gt 0 ]; do
  case $1 in
  --dry-run) dry=yes; shift ;;
  --wait) wait=--wait; shift ;;
  --account|--partition|--qos) need "$@"; pass="$pass $1=$2"; shift 2 ;;
  --cpus) need "$@"; cpus=$2; shift 2 ;;
  --class-cpus) need "$@"; class_cpus=$2; shift 2 ;;
  --class-mem) need "$@"; class_mem=$2; shift 2 ;;
  --class-time) need "$@"; class_time=$2; shift 2 ;;
  --resources) need "$@"; resources=$2; shift 2 ;;
  --mem-margin) need "$@"; mem_margin=$2; shift 2 ;;
  --time-margin) need "$@"; time_margin=$2; shift 2 ;;
  --min-time) need "$@"; min_time=$2; shift 2 ;;
  --pack) need "$@"; pack=$2; shift 2 ;;
  --max-array) need "$@"; max_array=$2; shift 2 ;;
  --no-exclusive) exclusive=no; shift ;;
  --table) need "$@"; table=$2; shift 2 ;;
  --time) echo "submit.sh: --time is per class now: --class-time CLASS=MINUTES (or --min-time)" >&2; exit 64 ;;
  -*) echo "submit.sh: unknown option $1" >&2; echo "$usage" >&2; exit 64 ;;
  *) break ;;
  esac
done
if [ -n "$table" ]; then [ $# -eq 1 ] || { echo "$usage" >&2; exit 64; }; out_arg=$1
else [ $# -eq 2 ] || { echo "$usage" >&2; exit 64; }; out_arg=$2; fi
[ -r "$resources" ] || { echo "submit.sh: $resources: cannot read the resources table" >&2; exit 66; }
for v in "$pack" "$max_array" "$min_time"; do
  case $v in ''|*[!0-9]*) echo "submit.sh: --pack, --max-array and --min-time take whole numbers, not '$v'" >&2; exit 64 ;; esac
done
# The sbatch scripts and make rules the tasks run split paths at spaces and quote with ': such a
# folder would plan tasks that each fail, so it is refused here, before anything is submitted.
case $(cd "$(dirname -- "$out_arg")" 2>/dev/null && pwd)/$(basename -- "$out_arg") in
  *[[:space:]\'\"\\]*) echo "submit.sh: $out_arg: an output folder whose path holds spaces, quotes or backslashes cannot be used; choose another" >&2; exit 64 ;;
esac
mkdir -p "$out_arg/slurm/logs"
out=$(cd "$out_arg" && pwd)
s="$out/slurm"
if [ -n "$table" ]; then
  [ -r "$table" ] || { echo "submit.sh: $table: cannot read the runs table" >&2; exit 66; }
  cp "$table" "$s/runs.tsv.tmp"
else
  sh "$here/table.sh" "$1" "$out" > "$s/runs.tsv.tmp"
fi
mv "$s/runs.tsv.tmp" "$s/runs.tsv"
rm -rf "$s/plan"
mkdir -p "$s/plan"
# The targets already there (a resubmission submits the rest).
tab=$(printf '\t')
awk -F'\t' '$2 < 9' "$s/runs.tsv" | while IFS="$tab" read -r _ _ target _; do
  if [ -e "$target" ]; then printf '%s\n' "$target"; fi
done > "$s/plan/exists"
awk -v outdir="$s/plan" -v pack="$pack" -v mem_margin="$mem_margin" -v time_margin="$time_margin" \
  -v min_time="$min_time" -v max_array="$max_array" -v cpus_override="$cpus" -v class_cpus="$class_cpus" \
  -v class_mem="$class_mem" -v class_time="$class_time" -f "$here/plan.awk" \
  "$resources" "$s/plan/exists" "$s/runs.tsv" > "$s/plan/jobs.tsv"
awk -F'\t' '$2 >= 9' "$s/runs.tsv" > "$s/collect.tsv"

# Sets $id: sbatch --parsable prints "id" or "id;cluster", the id alone; --dry-run prints the
# sbatch line and makes up an id (DRY1, DRY2, ...).
ids=0
submit() {
  ids=$((ids + 1))
  if [ $dry = yes ]; then
    echo "sbatch $*"
    id="DRY$ids"
  else
    r=$(sbatch "$@") || { echo "submit.sh: sbatch failed: sbatch $*" >&2; exit 69; }
    id=${r%%;*}
  fi
}
all_ids="" njobs=0 ntasks=0 nruns=0 peak=0 core_s=0 est_s=0
while IFS="$tab" read -r job tasks class jcpus mem minutes excl deps lines est; do
  dependency=""
  if [ "$deps" != "-" ]; then
    refs=""
    for d in $(echo "$deps" | tr ',' ' '); do
      eval "jid=\$id_${d%%:*}"
      refs="$refs:${jid}_${d#*:}"
    done
    dependency="--dependency=afterok$refs"
  fi
  x=""
  [ "$excl" = yes ] && [ $exclusive = yes ] && x="--exclusive"
  f=$(printf '%s/plan/job-%03d.tsv' "$s" "$job")
  # shellcheck disable=SC2086 # $pass, $x and $dependency are lists of options or empty
  submit --parsable --kill-on-invalid-dep=yes $pass $x $dependency --array=1-"$tasks" \
    --cpus-per-task="$jcpus" --mem="${mem}M" --time="$minutes" --job-name="tec-$class" \
    --output="$s/logs/%x-%A_%a.out" "$here/array.sbatch" "$f"
  eval "id_$job=\$id"
  all_ids="$all_ids:$id"
  echo "job $id: $class, $lines runs in $tasks tasks, ${jcpus} CPU, ${mem} MB, $minutes min${x:+, exclusive}${dependency:+, after $(echo "$deps" | tr ',' ' ' | wc -w) tasks}"
  njobs=$((njobs + 1)) ntasks=$((ntasks + tasks)) nruns=$((nruns + lines))
  [ "$mem" -gt "$peak" ] && peak=$mem
  core_s=$((core_s + tasks * jcpus * minutes * 60)) est_s=$((est_s + est * jcpus))
done < "$s/plan/jobs.tsv"
echo "submitted $nruns runs ($(wc -l < "$s/plan/exists") already there) in $ntasks tasks of $njobs arrays; at most ${peak} MB a task; about $(((est_s + 1800) / 3600)) core-hours of work estimated, $((core_s / 3600)) requested"
collect="--parsable $pass ${all_ids:+--dependency=afterany$all_ids} --cpus-per-task=${cpus:-1} --mem=2G --time=60 --job-name=tec-collect"
if [ $dry = yes ] || [ -z "$wait" ]; then
  # shellcheck disable=SC2086
  submit $collect --output="$s/logs/%x-%j.out" "$here/collect.sbatch" "$s/collect.tsv" "$s/runs.tsv"
  echo "collector: job $id"
  exit 0
fi
# --wait: sbatch returns with the collector's exit status (1: some outputs are missing).
status=0
# shellcheck disable=SC2086
r=$(sbatch $collect --wait --output="$s/logs/%x-%j.out" "$here/collect.sbatch" "$s/collect.tsv" "$s/runs.tsv") || status=$?
echo "collector: job ${r%%;*}, exit status $status"
exit $status
