#!/bin/sh
# The runs table of a grid for Slurm: runs.sh's lines (STUDY LEVEL TARGET PREREQUISITES
# COMMAND) with @THREADS@ where each command's thread count goes (array.sbatch puts in
# SLURM_CPUS_PER_TASK). The same definitions make uses; BIN and DATA default as in the
# Makefile.   Usage: table.sh GRID OUT
set -eu
[ $# -eq 2 ] || { echo "usage: table.sh GRID OUT" >&2; exit 64; }
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
mkdir -p "$2"
out=$(cd "$2" && pwd)
if [ -z "${BIN+set}" ]; then
  BIN=""
  [ -x "$root/build/tools/tec-cover" ] && BIN="$root/build/tools/"
fi
: "${DATA:=$(cd "$root/.." && pwd)/shared/data}"
GRID=$1 OUT=$out BIN=$BIN DATA=$DATA THREADS=@THREADS@ exec sh "$here/../experiments/runs.sh"
