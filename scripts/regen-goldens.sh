#!/usr/bin/env bash
# Regenerates the golden files in testdata/golden from tests/golden/cases.txt, and records in
# testdata/golden/REGENERATED.md which files changed, how (tec-diff's first lines against the
# committed ones) and why (the reason given), for the commit that carries them.
# Usage: scripts/regen-goldens.sh "WHY THE OUTPUTS CHANGED" [BUILD_DIR]   (default: build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
why=${1:-}
[ -n "$why" ] || { echo "regen-goldens.sh: say why the outputs changed (the first argument); it goes in testdata/golden/REGENERATED.md" >&2; exit 64; }
build=${2:-$root/build}
cmake --build "$build" --target tec-info tec-synth tec-diff tec-convert tec-laplace tec-eigs tec-target tec-cover -j "$(nproc)" >/dev/null
before=$(mktemp -d)
trap 'rm -rf "$before"' EXIT
cp -a "$root/testdata/golden/." "$before/"
grep -E '^[a-z]' "$root/tests/golden/cases.txt" | cut -d'|' -f1 | while read -r name; do
  bash "$root/tests/golden/run.sh" regen "$name" "$build/tools"
done
log=$root/testdata/golden/REGENERATED.md
changed=0
{
  echo
  echo "## $(date -u +%Y-%m-%d): $why"
  for f in "$root"/testdata/golden/*; do
    b=${f##*/}
    [ "$b" = REGENERATED.md ] && continue
    if [ ! -f "$before/$b" ]; then echo "- $b: new"; changed=1
    elif ! cmp -s "$f" "$before/$b"; then
      changed=1
      echo "- $b:"
      "$build/tools/tec-diff" "$f" "$before/$b" --strict --max-lines 5 2>&1 | sed 's/^/    /' | head -n 6 || :
    fi
  done
} > "$before/entry.md"
if grep -q '^- ' "$before/entry.md"; then
  cat "$before/entry.md" >> "$log"
  echo "Recorded in testdata/golden/REGENERATED.md; review with: git diff testdata/golden"
else
  echo "No golden file changed."
fi
{ /usr/bin/python3 "$root/tests/golden/anchors.py" "$root/testdata/golden" &&
  { /usr/bin/python3 "$root/tests/golden/anchors.py" "$root/testdata/golden" --peer "$root/../shared/peer"; [ $? -ne 1 ]; }; } || {
  echo "regen-goldens.sh: a regenerated golden file fails its anchors (tests/golden/anchors.py): do not commit it" >&2; exit 1; }
