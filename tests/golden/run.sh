#!/usr/bin/env bash
# Golden-file test driver.
#   run.sh check CASE BIN_DIR OUT_DIR   run CASE, compare its output with testdata/golden (tec-diff)
#   run.sh regen CASE BIN_DIR           run CASE writing straight into testdata/golden
set -euo pipefail
mode=$1 name=$2 bin=$3 out=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
line=$(grep -E "^${name}[[:space:]]*\|" "$here/cases.txt") || { echo "run.sh: no golden case '$name'" >&2; exit 2; }
IFS='|' read -r _ file cmd opts <<<"$line"
trim() { local s=$1; s=${s#"${s%%[![:space:]]*}"}; echo "${s%"${s##*[![:space:]]}"}"; }
file=$(trim "$file"); cmd=$(trim "$cmd"); opts=$(trim "${opts:-}")
golden="$root/testdata/golden/$file"
case $mode in
  regen) target=$golden; mkdir -p "$root/testdata/golden" ;;
  check) mkdir -p "$out"; target="$out/$file"; rm -f "$target" ;;
  *) echo "run.sh: mode must be check or regen" >&2; exit 2 ;;
esac
cd "$root"
PATH="$bin:$PATH" eval "${cmd//\{out\}/$target}"
[ "$mode" = regen ] && { echo "regenerated testdata/golden/$file"; exit 0; }
[ -f "$golden" ] || { echo "run.sh: no golden file testdata/golden/$file (run scripts/regen-goldens.sh)" >&2; exit 1; }
# shellcheck disable=SC2086  # opts is a list of tec-diff options
"$bin/tec-diff" "$target" "$golden" $opts
