#!/bin/sh
# The main job end to end on data the project generates: a partial, noisy RGB-D-like capture
# of a cup with a red 'X' (tec-synth), inspected and converted along the pipeline.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
sh "$root/scripts/install-deps.sh"
# Every tool: the tec-tools target lists them all (tec-view is the last step below).
sh "$root/scripts/build.sh" --target tec-tools
PATH="$root/build/tools:$PATH"
out="$root/testdata/demo"
mkdir -p "$out"
set -x
tec-synth --shape cylinder --radius 0.04 --height 0.1 -n 6000 --view -1,0,0 --noise 0.0005 \
  --sampling uneven --target x --seed 1 -o "$out/cup.ply"
tec-info "$out/cup.ply"
tec-convert "$out/cup.ply" -o "$out/cup.xyz"
# The robust Laplacian of the capture, after the paper's 3 mm voxel filter.
tec-laplace "$out/cup.ply" --voxel 0.003 -k 40 -o "$out/cup.h5" --ply "$out/cup_boundary.ply"
# Its first 200 eigenpairs (the paper's n_M), added to the same file.
tec-eigs "$out/cup.h5" -k 200 -o "$out/cup_eigs.h5"
tec-info "$out/cup_eigs.h5"
# The coverage target: the red 'X' the camera saw (the paper's rule), with a viewing PLY.
tec-target "$out/cup_eigs.h5" --red-full -o "$out/cup_target.h5" --ply "$out/cup_target.ply" --json
# The coverage loop: one virtual agent, 1000 steps, from the side of the cup; the trajectory,
# the surface normals the controller tracks and the metric are in /cover, the final fields in the PLY.
tec-cover "$out/cup_target.h5" --start 0.04,0,0.05 --radius 0.0075 --v-max 0.003 --a-max 0.003 \
  --steps 1000 -o "$out/cup_cover.h5" --ply "$out/cup_cover.ply" --json
# Three more starts, then the figures: the metric over time (mean ± std) and the cup coloured by
# coverage with the first run's path.
for s in 0,0.04,0.02 -0.04,0,0.07 0,-0.04,0.03; do
  tec-cover "$out/cup_target.h5" --start "$s" --radius 0.0075 --v-max 0.003 --a-max 0.003 --steps 1000 \
    -o "$out/cup_cover_$s.h5" -q
done
tec-eval "$out/cup_cover.h5" "$out"/cup_cover_*.h5 --metric epsilon_p --plot "$out/cup_metric.png" \
  --render "$out/cup_coverage.png" --color-by c --csv "$out/cup_metric.csv" --json
# The robot side: a Franka Panda pressing a sponge with 5 N while following the first 10 s of the
# agent (simulated at 1 kHz), and the controller replayed against the log it wrote.
tec-track simulate --cover "$out/cup_cover.h5" --steps 10 -o "$out/cup_robot.h5" --json
tec-track replay --log "$out/cup_robot.h5" --line-by log -o "$out/cup_replay.h5" --json
tec-eval "$out/cup_cover.h5" --track "$out/cup_robot.h5" --track-plot "$out/cup_robot_force.png" \
  --track-axis-plot "$out/cup_robot_axis.png" --track-distance-plot "$out/cup_robot_distance.png" --json
# The closed loop: a second capture after cleaning (the X's arms half as long) becomes the next
# target, voxel-filtered as the reference was.
tec-synth --shape cylinder --radius 0.04 --height 0.1 -n 6000 --view -1,0,0 --noise 0.0005 \
  --sampling uneven --target x --target-size 0.01 --seed 1 -o "$out/cup_capture2.ply"
tec-target --measured "$out/cup_capture2.ply" --voxel 0.003 --reference "$out/cup_target.h5" -o "$out/cup_next.h5" --json
# The run as one page that opens offline in any browser: orbit the cup, replay the coverage.
tec-view "$out/cup_cover.h5" -o "$out/cup.html" --json
echo "demo: open $out/cup.html in a browser" >&2
