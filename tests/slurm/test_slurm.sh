#!/bin/sh
# A real Slurm cluster on localhost (Debian's munge, slurmctld, slurmd; nothing of the
# system's configuration used): submits the tiny grid of share/tec/experiments through
# share/tec/slurm/submit.sh, waits, and checks every output and the aggregate; then a runs
# table of its own shows the run graph at work: a run starts before an unrelated slow one
# ends, a failing run cancels only what depends on it and the collector names it, short
# leaves are packed several to a task, and a resubmission submits only what is missing. If
# the cluster does not start, the test fails and prints the daemons' logs. Needs root (or
# passwordless sudo) to run the daemons.
# Usage: test_slurm.sh TOOLS_DIR
set -eu
tools=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
fail() {
  echo "test_slurm: FAIL: $*" >&2
  for f in "$d"/log/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -n 40 "$f" >&2; }; done
  for f in "$d"/out/slurm/logs/*; do [ -f "$f" ] && grep -l -i -e error -e fail "$f" >/dev/null 2>&1 && { echo "--- $f" >&2; tail -n 20 "$f" >&2; }; done
  exit 1
}
as_root=""
if [ "$(id -u)" != 0 ]; then
  sudo -n true 2>/dev/null || { echo "test_slurm: FAIL: starting slurmctld, slurmd and munged needs root or passwordless sudo" >&2; exit 1; }
  as_root="sudo -n"
fi
for p in munged slurmctld slurmd sbatch sinfo squeue scontrol; do
  command -v "$p" >/dev/null 2>&1 || [ -x "/usr/sbin/$p" ] || { echo "test_slurm: FAIL: $p missing (apt-get install munge slurmctld slurmd slurm-client)" >&2; exit 1; }
done
d=$(mktemp -d /tmp/tec-slurm.XXXXXX)
chmod 755 "$d"
mkdir -p "$d/munge" "$d/state" "$d/spool" "$d/log"
chmod 711 "$d/munge"
export SLURM_CONF="$d/slurm.conf"
cleanup() {
  $as_root env SLURM_CONF="$SLURM_CONF" scontrol shutdown >/dev/null 2>&1 || :
  for pid in "$d/slurmd.pid" "$d/slurmctld.pid" "$d/munge/munged.pid"; do
    # scontrol shutdown may remove the file between the test and the read.
    p=$(cat "$pid" 2>/dev/null) || continue
    [ -n "$p" ] || continue
    $as_root kill "$p" 2>/dev/null || :
    for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 "$p" 2>/dev/null || break; sleep 0.5; done
  done
  $as_root rm -rf "$d"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$d/munge/munge.key"
$as_root /usr/sbin/munged --force --key-file="$d/munge/munge.key" --socket="$d/munge/munge.socket" \
  --pid-file="$d/munge/munged.pid" --log-file="$d/log/munged.log" --seed-file="$d/munge/seed" || fail "munged did not start"
host=$(hostname -s)
# Ports away from a system Slurm's 6817/6818; the node as large as the machine; addresses
# given, because a fresh machine's own name need not resolve (no /etc/hosts entry).
port=$((16800 + $$ % 1000))
# The node's memory as the machine has it (jobs ask for theirs: submit.sh's --mem).
mem_mb=$(awk '/^MemTotal:/ { print int($2 / 1024) - 512 }' /proc/meminfo)
cat > "$SLURM_CONF" <<CONF
ClusterName=tectest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$d/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
NodeName=$host NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$(nproc) RealMemory=$mem_mb State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
$as_root env SLURM_CONF="$SLURM_CONF" /usr/sbin/slurmctld || fail "slurmctld did not start"
$as_root env SLURM_CONF="$SLURM_CONF" /usr/sbin/slurmd || fail "slurmd did not start"
up=no
for _ in $(seq 1 60); do
  if timeout 5 sinfo -h -o '%T' 2>/dev/null | grep -q -x idle; then up=yes; break; fi
  sleep 1
done
[ $up = yes ] || fail "the node never became idle: $(sinfo 2>&1 | tr '\n' ' ')"
echo "test_slurm: cluster up: $(sinfo -h -o '%P %D %T %c CPUs')"

out="$d/out"
BIN="$tools/" DATA="" timeout 900 sh "$root/share/tec/slurm/submit.sh" --wait tiny "$out" || fail "the sweep did not finish (submit.sh status $?)"
# Every run's target, every figure, the index listing every run.
runs=0
while IFS="$(printf '\t')" read -r study level target prereq command; do
  [ -s "$target" ] || fail "missing output $target ($study, level $level)"
  [ "$level" -lt 9 ] && runs=$((runs + 1))
done < "$out/slurm/runs.tsv"
[ "$runs" -ge 12 ] || fail "only $runs runs in the table"
count=$(sed -n 's/^  "count": \([0-9]*\),*$/\1/p' "$out/index.json")
[ "$count" = "$runs" ] || fail "index.json lists $count runs, the table has $runs"
head -c 8 "$out/figures/fig7-bowl.png" | od -An -tx1 | tr -d ' \n' | grep -q '^89504e470d0a1a0a$' || fail "fig7-bowl.png is not a PNG"
grep -q '^modes,' "$out/figures/fig7-bowl.csv" || grep -q 'modes' "$out/figures/fig7-bowl.csv" || fail "fig7-bowl.csv has no groups by n_M"
# The arrays' tasks ran with the threads Slurm gave them.
grep -q -- 'tec-cover .* --threads 1 ' "$out"/slurm/logs/tec-cover-*.out || fail "the array tasks did not get --threads from SLURM_CPUS_PER_TASK"
grep -q '@THREADS@' "$out/slurm/runs.tsv" || fail "the table has no @THREADS@ placeholder"
# Short coverage runs are packed: fewer tasks than runs.
cover_tasks=$(ls "$out"/slurm/logs/tec-cover-*.out | wc -l)
cover_runs=$(awk -F'\t' '$5 ~ /tec-cover/ && $2 < 9' "$out/slurm/runs.tsv" | wc -l)
[ "$cover_tasks" -lt "$cover_runs" ] || fail "$cover_runs coverage runs took $cover_tasks tasks: not packed"
# A resubmission finds everything there: it submits nothing but the collector.
resub=$(BIN="$tools/" DATA="" timeout 300 sh "$root/share/tec/slurm/submit.sh" --wait tiny "$out") || fail "the resubmission failed"
echo "$resub" | grep -q '^submitted 0 runs' || fail "the resubmission submitted runs: $resub"
echo "test_slurm: ok: $runs runs and $(ls "$out/figures" | wc -l) figure files through Slurm, $cover_runs coverage runs in $cover_tasks tasks"

# The run graph, on a table of plain shell commands (STUDY LEVEL TARGET PREREQUISITES COMMAND
# POINTS): `slow` takes 20 s and nothing waits for it; `b` waits for `a` only; `bad` fails, and
# `after-bad` reads its output; five quick leaves read `a`; one figure reads `after-bad`.
w="$d/graph"
mkdir -p "$w"
row() { printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$@"; }
{
  row x 0 "$w/slow" "" "sleep 20; date +%s.%N > $w/slow" 0
  row x 0 "$w/a" "" "date +%s.%N > $w/a" 0
  row x 0 "$w/bad" "" "test -e $w/fixed || exit 3; touch $w/bad" 0
  row x 1 "$w/b" "$w/a" "date +%s.%N > $w/b" 0
  row x 1 "$w/after-bad" "$w/bad" "touch $w/after-bad" 0
  for k in 1 2 3 4 5; do row x 1 "$w/leaf$k" "$w/a" "touch $w/leaf$k" 0; done
  row figures 9 "$w/figure" "$w/after-bad $w/b" "touch $w/figure" 0
} > "$w/runs.tsv"
g="$d/graph-out"
# Packed: the table's 'other' class estimates 300 s a line; --pack 2000 puts the leaves together.
status=0
timeout 300 sh "$root/share/tec/slurm/submit.sh" --wait --pack 2000 --table "$w/runs.tsv" "$g" > "$d/graph.log" 2>&1 || status=$?
[ $status = 1 ] || { cat "$d/graph.log" >&2; fail "the collector should exit 1 with a failed run (got $status)"; }
[ -s "$w/b" ] && [ -s "$w/slow" ] || fail "b or slow did not run"
awk -v b="$(cat "$w/b")" -v s="$(cat "$w/slow")" 'BEGIN { exit !(b < s) }' || fail "b ($(cat "$w/b")) waited for the unrelated slow run ($(cat "$w/slow"))"
[ ! -e "$w/after-bad" ] || fail "after-bad ran though bad failed"
for k in 1 2 3 4 5; do [ -e "$w/leaf$k" ] || fail "leaf$k did not run: a failure elsewhere spread"; done
# b and the five leaves wait for the same task and nothing reads them: one task of six.
grep -q -x "task 1: 6 lines" "$g"/slurm/logs/tec-other-*.out || fail "b and the five leaves were not packed into one task: $(cat "$g"/slurm/logs/tec-other-*.out | tr '\n' ' ')"
cut -f3 "$g/slurm/failed.tsv" | sort | tr '\n' ' ' | grep -q -x "$w/after-bad $w/bad " || fail "failed.tsv lists $(cut -f3 "$g/slurm/failed.tsv" | tr '\n' ' ')"
grep -q "skipped $w/figure" "$g"/slurm/logs/tec-collect-*.out || fail "the collector did not name the figure it could not draw"
# Fixed, resubmitted: only the two missing runs go in, and the figure is drawn.
touch "$w/fixed"
plan=$(sh "$root/share/tec/slurm/submit.sh" --dry-run --table "$w/runs.tsv" "$g") || fail "the dry run failed"
echo "$plan" | grep -q '^submitted 2 runs' || fail "the resubmission plans $(echo "$plan" | grep '^submitted')"
[ "$(echo "$plan" | grep -c '^sbatch ')" = 3 ] || fail "the dry run should print 3 sbatch lines: $plan"
echo "$plan" | grep '^sbatch ' | grep -q -- "--dependency=afterok:DRY1_1 " || fail "after-bad does not wait for bad's task: $plan"
timeout 300 sh "$root/share/tec/slurm/submit.sh" --wait --table "$w/runs.tsv" "$g" > "$d/graph2.log" 2>&1 || { cat "$d/graph2.log" >&2; fail "the resubmission failed"; }
[ -e "$w/after-bad" ] && [ -e "$w/figure" ] || fail "the resubmission did not finish the graph"
[ ! -s "$g/slurm/failed.tsv" ] || fail "failed.tsv still lists $(cat "$g/slurm/failed.tsv")"
echo "test_slurm: ok: the run graph (no waiting for unrelated runs, failures contained and reported, packing, resubmission of the missing only)"
