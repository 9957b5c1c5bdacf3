#!/bin/sh
# share/tec/experiments as a user drives it: `make quick` runs every study and figure of the
# reduced grid; every run's output is there and in the results index; a second make has
# nothing to do; a sweep killed half way resumes to byte-identical outputs, leaving no
# partial file; a deleted run is the only run recomputed.
# Usage: test_make.sh TOOLS_DIR [DATA_DIR]
set -eu
tools=$(cd "$1" && pwd)
data=""
[ -n "${2:-}" ] && [ -d "$2" ] && data=$(cd "$2" && pwd)  # absent: the grid runs on tec-synth shapes only
here=$(cd "$(dirname "$0")" && pwd)
exp=$(cd "$here/../../share/tec/experiments" && pwd)
d=$(mktemp -d /tmp/tec-make.XXXXXX)
trap 'rm -rf "$d"' EXIT
fail() { echo "test_make: FAIL: $*" >&2; exit 1; }
m() { make --no-print-directory -C "$exp" BIN="$tools/" DATA="$data" OUT="$d/out" "$@"; }

# A DATA that is not there stops the sweep, saying so (it used to drop the cup and the plate
# silently); BIN works without its trailing slash.
if make --no-print-directory -C "$exp" BIN="$tools/" DATA=/nonexistent OUT="$d/bad" -n GRID=quick all > "$d/bad.log" 2>&1; then
  fail "DATA=/nonexistent did not stop make"
fi
grep -q 'DATA=/nonexistent: no cup_X.ply and plate_shapes.ply there' "$d/bad.log" || fail "no word on the missing DATA: $(cat "$d/bad.log")"
make --no-print-directory -C "$exp" BIN="$tools" DATA="$data" OUT="$d/slash" -n GRID=tiny all > "$d/slash.log" 2>&1 || fail "BIN without a slash: make -n failed"
grep -q "^$tools/tec-synth " "$d/slash.log" || fail "BIN without a trailing slash: $(grep -m1 tec-synth "$d/slash.log")"
rm -rf "$d/bad" "$d/slash"

m -j2 quick > "$d/make.log" 2>&1 || { tail -n 30 "$d/make.log" >&2; fail "make quick failed"; }
runs=0
while IFS="$(printf '\t')" read -r study level target prereq command; do
  [ -s "$target" ] || fail "missing $target ($study)"
  [ "$level" -lt 9 ] && runs=$((runs + 1))
done < "$d/out/runs.tsv"
count=$(sed -n 's/^  "count": \([0-9]*\),*$/\1/p' "$d/out/index.json")
[ "$count" = "$runs" ] || fail "index.json lists $count runs, runs.tsv $runs"
for f in fig4-sphere fig5-sphere fig7-bowl fig8-bowl fig9-bowl closed-bowl-a10 closed-bowl-aauto; do
  head -c 8 "$d/out/figures/$f.png" | od -An -tx1 | tr -d ' \n' | grep -q '^89504e470d0a1a0a$' || fail "$f.png is not a PNG"
done
m -q GRID=quick all || fail "a second make still had work to do"

# Kill a sweep half way (after its first coverage runs), resume it, compare with the first.
# The coverage study and what is made from it are done again; the preprocessing it reads is
# kept (redoing it too doubled this test's time and tested nothing more).
mkdir "$d/first"
for r in bowl/nm200-a10-s2 bowl/nm25-a1-s0; do cp "$d/out/coverage/$r.h5" "$d/first/$(echo "$r" | tr / _).h5"; done
rm -rf "$d/out/coverage" "$d/out/figures" "$d/out/index.json" "$d/out/index.csv"
(m -j2 GRID=quick all > "$d/killed.log" 2>&1) &
pid=$!
for _ in $(seq 1 200); do
  [ -n "$(ls "$d/out/coverage/bowl" 2>/dev/null | head -n 1)" ] && break
  sleep 0.05
done
pkill -TERM -P "$pid" 2>/dev/null || :
kill -TERM "$pid" 2>/dev/null || :
wait "$pid" 2>/dev/null || :
sleep 0.5
[ ! -e "$d/out/index.json" ] || fail "the sweep finished before it was killed"
left=$(find "$d/out" -name '*.tmp.*' | head -n 3)
[ -z "$left" ] || fail "partial files left by the killed sweep: $left"
m -j2 GRID=quick all > "$d/resume.log" 2>&1 || { tail -n 30 "$d/resume.log" >&2; fail "the resumed sweep failed"; }
for r in bowl/nm200-a10-s2 bowl/nm25-a1-s0; do
  cmp -s "$d/out/coverage/$r.h5" "$d/first/$(echo "$r" | tr / _).h5" || fail "$r.h5 differs after the resume"
done

# One run deleted: only it (and what aggregates it) is recomputed.
rm "$d/out/coverage/bowl/nm100-a10-s1.h5"
m -n GRID=quick all > "$d/dry.log"
grep -c 'tec-cover ' "$d/dry.log" | grep -q '^1$' || fail "make would run $(grep -c 'tec-cover ' "$d/dry.log") coverage runs, not 1"
grep -q 'nm100-a10-s1.h5 --summary' "$d/dry.log" || fail "the deleted run is not the one make would redo"
echo "test_make: ok: $runs runs, resumed and re-made"
