#!/bin/sh
# Configures and builds tec in build/ (Release). Extra arguments go to the build step (targets).
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DTEC_BUILD_BENCHMARKS=ON -DTEC_WITH_ROS=ON >"$root/build.log" 2>&1 || { cat "$root/build.log" >&2; exit 1; }
cmake --build "$root/build" -j "$(nproc)" "$@"
