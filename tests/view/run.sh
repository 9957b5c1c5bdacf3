#!/bin/sh
# tec-view end to end: a coverage run on a tec-synth bowl, its page, the page in headless
# Chromium (test_view.mjs: no console error, no request, drawn, target red where it
# projects, fields switch, the slider moves the agent), and the page holds no external URL.
# Usage: run.sh TOOLS_DIR WORK_DIR
set -eu
tools=$(cd "$1" && pwd)
mkdir -p "$2"
work=$(cd "$2" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "test_view: FAIL: $*" >&2; exit 1; }
command -v chromium >/dev/null 2>&1 || fail "chromium missing (apt-get install chromium)"
command -v npm >/dev/null 2>&1 || fail "npm missing"
# playwright-core, pinned by tests/view/package-lock.json, into the work folder.
cp "$here/package.json" "$here/package-lock.json" "$here/test_view.mjs" "$work/"
(cd "$work" && npm ci --no-audit --no-fund --ignore-scripts --loglevel=error) || fail "npm ci of playwright-core failed"
d="$work/run"
rm -rf "$d"
mkdir -p "$d"
"$tools/tec-synth" --shape hemisphere -n 3000 --target x --seed 1 -o "$d/s.ply" -q
"$tools/tec-laplace" "$d/s.ply" --eigs 100 -o "$d/l.h5" -q
"$tools/tec-target" "$d/l.h5" --red-full -o "$d/t.h5" -q
"$tools/tec-cover" "$d/t.h5" --start 0.02,0,-0.045 --radius 0.0075 --v-max 0.003 --a-max 0.003 --steps 300 --lean -o "$d/c.h5" -q
"$tools/tec-view" "$d/c.h5" -o "$d/run.html" -q
! grep -q -E '(src|href)="?(https?:)?//' "$d/run.html" || fail "the page refers to an external URL"
# A uniform random 10k bowl (gaps three times its mean spacing) and a mesh (a paraboloid grid
# as OBJ): both must read as closed surfaces.
"$tools/tec-synth" --shape hemisphere -n 10000 --seed 2 -o "$d/bowl.ply" -q
"$tools/tec-laplace" "$d/bowl.ply" -o "$d/bowl.h5" -q
"$tools/tec-view" "$d/bowl.h5" -o "$d/bowl.html" -q
awk 'BEGIN { n = 40; for (i = 0; i < n; ++i) for (j = 0; j < n; ++j) { x = (i / (n - 1) - 0.5) * 0.1; y = (j / (n - 1) - 0.5) * 0.1;
             printf "v %.6f %.6f %.6f\n", x, y, 5 * (x * x + y * y) }
             for (i = 0; i + 1 < n; ++i) for (j = 0; j + 1 < n; ++j) { a = i * n + j + 1; b = a + n;
             printf "f %d %d %d\nf %d %d %d\n", a, b, b + 1, a, b + 1, a + 1 } }' > "$d/grid.obj"
"$tools/tec-laplace" "$d/grid.obj" -o "$d/grid.h5" -q
"$tools/tec-view" "$d/grid.h5" -o "$d/grid.html" -q
node "$work/test_view.mjs" "$d/run.html" "$(command -v chromium)" "$d/bowl.html" "$d/grid.html"
