#!/bin/sh
# The figures of "Pages of tec-view" in docs/benchmarks.md: the page of a 10,000-step run on a
# 100,000-point sphere (agent radius 5 mm) and of the cup-sized 1,000-step run, their sizes,
# tec-view's time and peak memory (its own summary), and what the page's bytes are.
# Usage: bench/view_page.sh BUILD_TOOLS_DIR [WORK_DIR]
set -eu
tools=$(cd "$1" && pwd)
work=${2:-$(mktemp -d)}
mkdir -p "$work"
cd "$work"
page() {  # NAME POINTS STEPS RADIUS
  [ -f "$1.t.h5" ] || {
    "$tools/tec-synth" --shape sphere -n "$2" --target disk --seed 1 -o "$1.ply" -q
    "$tools/tec-laplace" "$1.ply" --eigs 200 -o "$1.l.h5" -q
    "$tools/tec-target" "$1.l.h5" --field target -o "$1.t.h5" -q
  }
  "$tools/tec-cover" "$1.t.h5" --start 0,0,-0.05 --steps "$3" --radius "$4" --lean -o "$1.c.h5" -q
  "$tools/tec-view" "$1.c.h5" -o "$1.html" --json > "$1.json"
  /usr/bin/python3 - "$1" <<'PY'
import json, re, sys
name = sys.argv[1]
s = json.load(open(name + ".json"))
html = open(name + ".html", encoding="utf-8").read()
# The page's parts: the viewer's script, and the data's buffers (base64) by name.
parts = {m.group(1): len(m.group(2)) for m in re.finditer(r'"([a-z_:/A-Z]+)":\{"b64":"([^"]*)"', html)}
big = sorted(parts.items(), key=lambda kv: -kv[1])[:6]
print(f"{name}: {s['points']} points, {s['steps']} steps: page {s['bytes'] / 1e6:.2f} MB in "
      f"{s['timings']['total_s']:.2f} s, peak {s['peak_memory_bytes'] / 1e6:.0f} MB; largest parts (MB): "
      + ", ".join(f"{k} {v / 1e6:.2f}" for k, v in big))
PY
}
page sphere100k 100000 10000 0.005
page cup 1500 1000 0.0075
