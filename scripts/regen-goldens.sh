#!/usr/bin/env bash
# Regenerates every golden file in testdata/golden from tests/golden/cases.txt.
# Usage: scripts/regen-goldens.sh [BUILD_DIR]   (default: build; builds the tools first)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
cmake --build "$build" --target tec-info tec-synth tec-diff tec-convert tec-laplace tec-eigs tec-target tec-cover -j "$(nproc)" >/dev/null
grep -E '^[a-z]' "$root/tests/golden/cases.txt" | cut -d'|' -f1 | while read -r name; do
  bash "$root/tests/golden/run.sh" regen "$name" "$build/tools"
done
echo "Review with: git diff --stat testdata/golden"
