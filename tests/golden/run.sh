#!/usr/bin/env bash
# Golden-file test driver.
#   run.sh check CASE BIN_DIR OUT_DIR   run CASE, compare its output with testdata/golden (tec-diff)
#   run.sh regen CASE BIN_DIR           run CASE writing straight into testdata/golden
set -euo pipefail
mode=$1 name=$2 bin=$3 out=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
line=$(grep -E "^${name}[[:space:]]*\|" "$here/cases.txt") || { echo "run.sh: no golden case '$name'" >&2; exit 2; }
IFS='|' read -r _ file opts cmd <<<"$line"  # cmd takes the rest, '|' included
trim() { local s=$1; s=${s#"${s%%[![:space:]]*}"}; echo "${s%"${s##*[![:space:]]}"}"; }
file=$(trim "$file"); cmd=$(trim "$cmd"); opts=$(trim "${opts:-}")
golden="${TEC_GOLDEN_DIR:-$root/testdata/golden}/$file"
case $mode in
  regen) mkdir -p "$(dirname "$golden")"; tmpdir=$(mktemp -d); trap 'rm -rf "$tmpdir"' EXIT; target="$tmpdir/$file" ;;
  check) mkdir -p "$out"; target="$out/$file"; rm -f "$target" ;;
  *) echo "run.sh: mode must be check or regen" >&2; exit 2 ;;
esac
cd "$root"
PATH="$bin:$PATH" eval "${cmd//\{out\}/$target}"
if [ "$mode" = regen ]; then
  # Replace the golden file only when its content changed (timings alone do not count).
  # shellcheck disable=SC2086
  if [ -f "$golden" ] && "$bin/tec-diff" -q "$target" "$golden" $opts; then echo "unchanged testdata/golden/$file"
  else mv "$target" "$golden"; echo "regenerated testdata/golden/$file"; fi
  exit 0
fi
[ -f "$golden" ] || { echo "run.sh: no golden file testdata/golden/$file (run scripts/regen-goldens.sh)" >&2; exit 1; }
# shellcheck disable=SC2086  # opts is a list of tec-diff options
"$bin/tec-diff" "$target" "$golden" $opts
