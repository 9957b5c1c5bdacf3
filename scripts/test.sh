#!/bin/sh
# The whole test suite, in stages, cheapest and likeliest to fail first: the release build;
# its lint, unit and CLI tests; the rest of its tests (golden files and their anchors, Python
# interoperability, the benchmarks' checked smokes, the experiments' `make quick`, the Slurm
# test on a single-node cluster of Debian's daemons, tec-view in Chromium, the install); then
# one clang build with AddressSanitizer and UBSan for a short libFuzzer run of each reader and
# the unit and CLI tests again under the sanitizers. Installs what it needs first. Each stage's
# time is printed at the end, also when a stage fails.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=$(nproc)
stages=""
started=$(date +%s)
stage_start=$started
report() {
  status=$?
  now=$(date +%s)
  echo
  echo "test.sh: stages (seconds)"
  printf '%s' "$stages" | awk -F'|' '{ printf "  %-40s %5d\n", $1, $2 }'
  [ -n "${current:-}" ] && [ "$status" -ne 0 ] && printf '  %-40s %5d  FAILED\n' "$current" $((now - stage_start))
  printf '  %-40s %5d\n' "total" $((now - started))
  if [ -n "$skips" ]; then echo "test.sh: skipped, and why"; printf '%s' "$skips"; fi
}
trap report EXIT
begin() { current=$1; stage_start=$(date +%s); echo "test.sh: $current" >&2; }
# The tests ctest's last run in build dir $1 skipped, each with the reason it gave: a check that
# cannot run says so, here and at the end, rather than passing.
skips=""
note_skips() {
  log=$1/Testing/Temporary/LastTest.log
  [ -f "$log" ] || return 0
  found=$(awk '/^[0-9]+\/[0-9]+ Testing: / { name = $3; why = ""; grab = 0; skipped = 0; next }
    grab == 1 { why = $0; grab = 2 }
    /: Skipped$/ { grab = 1 }
    tolower($0) ~ /skipped:/ && why == "" { why = $0 }
    /SKIPPED|Skipped|Skip regular expression/ { skipped = 1 }
    /^"[^"]*" end time:/ { if (skipped) printf "  skipped %s: %s\n", name, why }' "$log")
  [ -n "$found" ] && skips="$skips$found
"
  return 0
}
end() { stages="$stages$current|$(($(date +%s) - stage_start))
"; current=""; }

begin "install the Debian packages"
sh "$root/scripts/install-deps.sh"
end
begin "release build"
sh "$root/scripts/build.sh"
end
begin "lint, unit and CLI tests"
(cd "$root/build" && ctest --output-on-failure -j "$jobs" -L '^(lint|unit|cli)$')
note_skips "$root/build"
end
begin "golden, Python, bench, experiments, Slurm"
# One more test than cores: the Slurm test mostly waits for its daemons.
(cd "$root/build" && ctest --output-on-failure -j "$((jobs + 1))" -LE '^(lint|unit|cli)$')
note_skips "$root/build"
end
# One clang build with AddressSanitizer and UBSan serves two runs: a short libFuzzer run of
# every reader, and the unit and CLI tests again under the sanitizers (the golden, Python,
# experiment and Slurm tests are the release build's). TEC_SANITIZE_TESTS=0 skips the second.
# A unity build: each floor compiles as a few translation units, which halves the time of a
# build whose headers (Eigen, JSON, CLI11) cost more than its own code; the release build,
# which the golden files come from, compiles file by file.
begin "sanitizer build (clang, unity)"
generator=""
[ ! -f "$root/build-fuzz/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1 && generator="-G Ninja"
# shellcheck disable=SC2086  # the generator is two words or none
CC=clang CXX=clang++ cmake -S "$root" -B "$root/build-fuzz" $generator -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DTEC_SANITIZE=ON -DTEC_BUILD_TESTS=ON \
  -DTEC_BUILD_FUZZERS=ON -DTEC_FUZZ_SECONDS="${TEC_FUZZ_SECONDS:-20}" -DCMAKE_UNITY_BUILD=ON >"$root/build-fuzz.log" 2>&1 \
  || { cat "$root/build-fuzz.log" >&2; exit 1; }
targets="fuzzers"
[ "${TEC_SANITIZE_TESTS:-1}" != 0 ] && targets="$targets tec_unit_tests tec_cli_tests"
# shellcheck disable=SC2086  # the targets are words
cmake --build "$root/build-fuzz" --target $targets -j "$jobs"
end
begin "fuzzing every reader"
# Each fuzzer is one process on one core, its inputs fixed by seed and count: two at once.
(cd "$root/build-fuzz" && ctest --output-on-failure -j "$jobs" -R '^fuzz[.]')
note_skips "$root/build-fuzz"
end
if [ "${TEC_SANITIZE_TESTS:-1}" != 0 ]; then
  begin "unit and CLI tests under the sanitizers"
  # Leaks are not checked: libhdf5 and the OpenMP runtime keep their globals to exit.
  # Five tests that repeat at scale what smaller ones run under the sanitizers too (the reach
  # sweep with collisions and against brute force, place's poses, simulate and replay): each
  # takes 1-4 minutes here against seconds in the release build, which ran them above.
  heavy='Reach.TheInsideOfAPotFromTheWrongSideIsBlockedByThePot Reach.TheSweepAgreesWithBruteForceAwayFromTheBorder
    CliReach.PlaceFindsTheBestPoseAndTheFewestSetupsForAStripLongerThanTheReach
    CliTrack.SimulateThenReplayAgreeByDefault CliTrack.TheCoverageTheArmAchievedIsThePlansAndFallsWhereContactWasLost'
  # shellcheck disable=SC2086  # the names are words
  pattern=$(printf '%s\n' $heavy | sed 's/[.]/[.]/g' | paste -sd'|' -)
  (cd "$root/build-fuzz" && ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --output-on-failure -j "$jobs" -L '^(unit|cli)$' -E "^($pattern)\$")
  for t in $heavy; do skips="$skips  skipped $t under the sanitizers: the release build ran it; smaller tests run its code here
"; done
  note_skips "$root/build-fuzz"
  end
fi
# The tests write in the build trees only: a checkout stays as it was (no new corpus files,
# no outputs left beside the sources).
if command -v git >/dev/null 2>&1 && git -C "$root" rev-parse --git-dir >/dev/null 2>&1; then
  left=$(git -C "$root" status --porcelain --untracked-files=all -- . ':!build' ':!build-fuzz' ':!build.log' ':!build-fuzz.log' \
    ':!testdata/demo' | head -n 5)
  if [ -n "$left" ]; then
    echo "test.sh: the tests left files in the source tree:" >&2
    echo "$left" >&2
    exit 1
  fi
fi
