#!/bin/sh
# A real Slurm cluster on localhost (Debian's munge, slurmctld, slurmd; nothing of the
# system's configuration used): submits the tiny grid of share/tec/experiments through
# share/tec/slurm/submit.sh (six job arrays, 25 runs, then the collector), waits, and checks
# every output and the aggregate. If the cluster does not start, the test fails and prints
# the daemons' logs. Needs root (or passwordless sudo) to run the daemons.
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
NodeName=$host NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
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
grep -q -- 'tec-cover .* --threads 1 ' "$out"/slurm/logs/tec-L3-*.out || fail "the array tasks did not get --threads from SLURM_CPUS_PER_TASK"
grep -q '@THREADS@' "$out/slurm/runs.tsv" || fail "the table has no @THREADS@ placeholder"
# A resubmission finds everything there and only re-collects.
BIN="$tools/" DATA="" timeout 300 sh "$root/share/tec/slurm/submit.sh" --wait tiny "$out" >/dev/null || fail "the resubmission failed"
grep -h 'already there' "$out"/slurm/logs/tec-L3-*.out | wc -l | grep -q -v '^0$' || fail "a resubmitted run was recomputed"
echo "test_slurm: ok: $runs runs and $(ls "$out/figures" | wc -l) figure files through Slurm"
