#!/bin/sh
# The whole test suite: unit, CLI, golden-file and Python interoperability tests, the
# experiments' `make quick` and the Slurm test on a single-node cluster of Debian's daemons
# (ctest), then a short libFuzzer run of the PLY reader (clang). Installs what it needs first.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
sh "$root/scripts/install-deps.sh"
sh "$root/scripts/build.sh"
(cd "$root/build" && ctest --output-on-failure -j "$(nproc)")
# Fuzzing needs clang's libFuzzer: a separate build of the parser only.
CC=clang CXX=clang++ cmake -S "$root" -B "$root/build-fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTEC_BUILD_TESTS=OFF -DTEC_BUILD_FUZZERS=ON -DTEC_FUZZ_SECONDS="${TEC_FUZZ_SECONDS:-30}" >"$root/build-fuzz.log" 2>&1 \
  || { cat "$root/build-fuzz.log" >&2; exit 1; }
cmake --build "$root/build-fuzz" --target fuzz_ply -j "$(nproc)"
(cd "$root/build-fuzz" && ctest --output-on-failure)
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
