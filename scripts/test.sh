#!/bin/sh
# The whole test suite: unit, CLI, golden-file and Python interoperability tests, the
# experiments' `make quick` and the Slurm test on a single-node cluster of Debian's daemons
# (ctest), then a short libFuzzer run of each reader (clang), then the unit and CLI tests
# under AddressSanitizer and UBSan. Installs what it needs first.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
sh "$root/scripts/install-deps.sh"
sh "$root/scripts/build.sh"
(cd "$root/build" && ctest --output-on-failure -j "$(nproc)")
# One clang build with AddressSanitizer and UBSan serves two runs: a short libFuzzer run of
# every reader, and the unit and CLI tests again under the sanitizers (the golden, Python,
# experiment and Slurm tests are the release build's). TEC_SANITIZE_TESTS=0 skips the second.
CC=clang CXX=clang++ cmake -S "$root" -B "$root/build-fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DTEC_SANITIZE=ON -DTEC_BUILD_TESTS=ON \
  -DTEC_BUILD_FUZZERS=ON -DTEC_FUZZ_SECONDS="${TEC_FUZZ_SECONDS:-20}" >"$root/build-fuzz.log" 2>&1 \
  || { cat "$root/build-fuzz.log" >&2; exit 1; }
cmake --build "$root/build-fuzz" --target fuzzers -j "$(nproc)"
(cd "$root/build-fuzz" && ctest --output-on-failure -R '^fuzz[.]')
if [ "${TEC_SANITIZE_TESTS:-1}" != 0 ]; then
  cmake --build "$root/build-fuzz" --target tec_unit_tests tec_cli_tests -j "$(nproc)"
  # Leaks are not checked: libhdf5 and the OpenMP runtime keep their globals to exit.
  (cd "$root/build-fuzz" && ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --output-on-failure -j "$(nproc)" -L '^(unit|cli)$')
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
