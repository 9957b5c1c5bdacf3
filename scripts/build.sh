#!/bin/sh
# Configures and builds tec in build/ (Release). Extra arguments go to the build step (targets).
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
# Ninja for a new build tree (it compiles a target's files while the targets it links are still
# being built: 10 % less time on two cores than make); a tree configured before keeps its own.
generator=""
[ ! -f "$root/build/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1 && generator="-G Ninja"
# shellcheck disable=SC2086  # the generator is two words or none
cmake -S "$root" -B "$root/build" $generator -DCMAKE_BUILD_TYPE=Release -DTEC_BUILD_BENCHMARKS=ON -DTEC_WITH_ROS=ON >"$root/build.log" 2>&1 || { cat "$root/build.log" >&2; exit 1; }
cmake --build "$root/build" -j "$(nproc)" "$@"
