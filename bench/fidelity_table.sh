#!/bin/sh
# The table "Fidelity against the published pipeline" of docs/benchmarks.md: the neutral judge
# (bench/fidelity.py) at step 500, mean over the ten published starts, of tec's controllers on
# the authors' cup and plate (tec-laplace --voxel 0.003 -k 40 --eigs 200, tec-target --red-full;
# r_a 7.5 / 15 mm, 3 mm/step, 3 mm/step²). The peer's row is bench/notebook_agreement.py's.
# Deterministic: the same figures on any machine.
# Usage: bench/fidelity_table.sh BUILD_TOOLS_DIR [DATA_DIR (../shared/data)] [WORK_DIR]
set -eu
tools=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
data=${2:-$here/../../shared/data}
work=${3:-$(mktemp -d)}
mkdir -p "$work"
[ -f "$data/cup_X.ply" ] || { echo "fidelity_table: no shared data in $data" >&2; exit 77; }
printf '| run | cup | plate |\n|---|---|---|\n' > "$work/table.md"
for variant in "tec default|" "tec-0.1 (--preset tec-0.1)|--preset tec-0.1" \
               "the paper's controller at alpha = 10|--controller diffusion --alpha 10" "SMC|--controller smc"; do
  name=${variant%%|*} options=${variant#*|}
  row="| $name |"
  for obj in cup_X:0.0075 plate_shapes:0.015; do
    cloud=${obj%%:*} radius=${obj#*:}
    prep=$work/$cloud.t.h5
    if [ ! -f "$prep" ]; then
      "$tools/tec-laplace" "$data/$cloud.ply" --voxel 0.003 -k 40 --eigs 200 -o "$work/$cloud.l.h5" -q
      "$tools/tec-target" "$work/$cloud.l.h5" --red-full -o "$prep" -q
    fi
    runs=""
    for s in 0 1 2 3 4 5 6 7 8 9; do
      out=$work/$cloud-$(echo "$name" | tr -c 'a-z0-9' '_')-$s.h5
      # shellcheck disable=SC2086  # the variant's options are words
      "$tools/tec-cover" "$prep" --starts "$data/$cloud.starts.csv" --start-index "$s" --radius "$radius" --v-max 0.003 \
        --a-max 0.003 --steps 500 --lean -q -o "$out" $options
      runs="$runs $out"
    done
    # shellcheck disable=SC2086
    mean=$(/usr/bin/python3 "$here/fidelity.py" 500 "$radius" $runs | awk '$1 == "mean" {print $2}')
    row="$row $mean |"
  done
  echo "$row" | tee -a "$work/table.md"
done
echo "fidelity_table: $work/table.md"
