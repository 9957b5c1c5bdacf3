#!/bin/sh
# function_length.py against a made-up tree: a 90-line function fails it (naming the file, the
# line and the length), the same function with its reason passes, an 80-line one passes, and a
# lambda or a string with braces inside a function counts towards that function only.
# Usage: function_length_selftest.sh SCRIPT WORK_DIR
set -eu
script=$1 work=$2
rm -rf "$work"
mkdir -p "$work/lib"
body() {  # N lines: a function of N lines in all, with a lambda and braces in a string inside
  echo "int f$1(int x) {"
  echo "  auto g = [](int y) { return y + 1; };"
  echo '  const char* s = "{{{";'
  i=4
  while [ "$i" -lt "$1" ]; do echo "  x = g(x);"; i=$((i + 1)); done
  echo "}"
}
{ body 90; } > "$work/lib/long.cpp"
{ body 80; } > "$work/lib/fits.cpp"
if out=$(python3 "$script" "$work/lib" 2>&1); then echo "selftest: a 90-line function passed" >&2; exit 1; fi
echo "$out" | grep -q "long.cpp:1: f90 is 90 lines" || { echo "selftest: wrong report: $out" >&2; exit 1; }
! echo "$out" | grep -q fits.cpp || { echo "selftest: an 80-line function was reported: $out" >&2; exit 1; }
{ echo "// Long because a test needs one."; body 90; } > "$work/lib/long.cpp"
python3 "$script" "$work/lib" || { echo "selftest: the reason was not taken" >&2; exit 1; }
echo "function_length selftest: ok"
