#!/bin/sh
# The runs of the paper's studies (Section V-B), one per line, tab-separated:
#
#   STUDY  LEVEL  TARGET  PREREQUISITES  COMMAND  POINTS
#
# POINTS is the size of the cloud the command works on (0 when it is not a cloud's: figures),
# from which share/tec/slurm/submit.sh sizes a job's memory and time (resources.tsv); the
# loops below set SIZE before the lines they emit.
# The one definition of the experiments: the Makefile beside this file turns the lines into
# rules, and share/tec/slurm/submit.sh runs each LEVEL as a job array after the one before
# (a line depends only on lines of lower levels). Each COMMAND is one tool invocation with
# every parameter explicit; tools write their outputs atomically (and a JSON summary next to
# them), so an interrupted sweep resumes from what is there.
#
# Environment: GRID (tiny | quick | full), OUT (absolute folder of the results), BIN (the
# tools' folder, or empty for the PATH's), DATA (the authors' clouds: cup_X and plate_shapes;
# when absent, only tec-synth shapes, with a warning; DATA_REQUIRED=yes: an error instead),
# THREADS (a number, or the placeholder @THREADS@ that the Slurm script replaces with
# SLURM_CPUS_PER_TASK).
set -eu
: "${GRID:=quick}" "${OUT:?OUT must be set}" "${BIN=}" "${DATA=}" "${THREADS:=1}"
SHARE=$(cd "$(dirname "$0")" && pwd)

case $GRID in
tiny) # the Slurm test's grid: 12 coverage runs on the bowl, one small timing chain
  TIMING_NP="1000" TIMING_NM="25" TIMING_STEPS=50 NAIVE_NP_MAX=1000 TIMING_VOXELS=""
  OBJECTS="bowl" COVER_NM="25 100" COVER_ALPHA="1 10" COVER_STARTS="0 1 2" COVER_STEPS=200
  CLOSED_PAUSE="" CLOSED_STARTS="" CLOSED_STEPS=0 CLOSED_ALPHA="" FIG9_NM=100 FIG9_ALPHA=10
  COMPARE_STARTS="" COMPARE_GOAL=0 ROBUST_STARTS="" ROBUST_VARIANTS="" ;;
quick) # minutes on a laptop: every study and figure on a reduced grid (CI runs it)
  TIMING_NP="1000 3000 10000" TIMING_NM="25 100" TIMING_STEPS=100 NAIVE_NP_MAX=10000 TIMING_VOXELS="0.003 0.005"
  OBJECTS="bowl cup plate" COVER_NM="25 100 200" COVER_ALPHA="1 10 100" COVER_STARTS="0 1 2" COVER_STEPS=1000
  CLOSED_PAUSE="none 100 500" CLOSED_STARTS="0 1 2" CLOSED_STEPS=1000 CLOSED_ALPHA="10 auto" FIG9_NM=200 FIG9_ALPHA=10
  COMPARE_STARTS="0 1" COMPARE_GOAL=0.6 ROBUST_STARTS="0 1" ROBUST_VARIANTS="default tec-0.1" ;;
full) # the paper's grid: 3 objects x 4 n_M x 5 alpha x 10 starts, n_P to a million
  TIMING_NP="1000 3000 10000 30000 100000 300000 1000000" TIMING_NM="25 50 100 200" TIMING_STEPS=200
  NAIVE_NP_MAX=1000000 TIMING_VOXELS="0.0015 0.002 0.003 0.005"
  OBJECTS="bowl cup plate" COVER_NM="25 50 100 200" COVER_ALPHA="1 5 10 50 100" COVER_STARTS="0 1 2 3 4 5 6 7 8 9"
  COVER_STEPS=1000 CLOSED_PAUSE="none 100 200 500" CLOSED_STARTS="0 1 2 3 4 5 6 7 8 9" CLOSED_STEPS=2000
  CLOSED_ALPHA="10 auto"
  FIG9_NM=200 FIG9_ALPHA=10 COMPARE_STARTS="0 1 2 3 4 5 6 7 8 9" COMPARE_GOAL=0.6
  ROBUST_STARTS="0 1 2 3 4 5 6 7 8 9" ROBUST_VARIANTS="default tec-0.1 diffusion-a10 smc greedy" ;;
*) echo "runs.sh: GRID must be tiny, quick or full, not '$GRID'" >&2; exit 64 ;;
esac

# BIN: the tools' folder, with or without its trailing slash.
case $BIN in ''|*/) ;; *) BIN="$BIN/" ;; esac
have_data=no
[ -n "$DATA" ] && [ -f "$DATA/cup_X.ply" ] && [ -f "$DATA/plate_shapes.ply" ] && have_data=yes
if [ $have_data = no ] && [ "${DATA_REQUIRED:-no}" = yes ]; then
  echo "runs.sh: DATA=$DATA: no cup_X.ply and plate_shapes.ply there (the authors' captures); give their folder, or leave DATA unset to run without them" >&2
  exit 66
fi
if [ $have_data = no ]; then
  [ "$GRID" = tiny ] || echo "runs.sh: warning: no authors' captures at DATA=${DATA:-(unset)}: the cup and the plate are left out of every study" >&2
  OBJECTS=$(echo "$OBJECTS" | tr ' ' '\n' | grep -v -e '^cup$' -e '^plate$' | tr '\n' ' ')
  TIMING_VOXELS=""
fi

ALL_RUNS=""
SIZE=0
emit() {
  if [ "$2" -ge 9 ]; then size=0; else size=$SIZE; fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" "$5" "$size"
  [ "$2" -ge 9 ] || ALL_RUNS="$ALL_RUNS $3"
}
last() { for w in "$@"; do :; done; echo "$w"; }
T="--threads $THREADS"
P="$OUT/prep" F="$OUT/figures"

# The objects: source, agent radius (the paper: 7.5 mm, the plate 15 mm), starts.
radius() { case $1 in plate) echo 0.015 ;; *) echo 0.0075 ;; esac; }
starts() { case $1 in cup) echo "$DATA/cup_X.starts.csv" ;; plate) echo "$DATA/plate_shapes.starts.csv" ;; *) echo "$SHARE/starts/$1.starts.csv" ;; esac; }
# The clouds' sizes as the studies use them (the captures after the 3 mm voxel filter).
points_of() { case $1 in cup) echo 1511 ;; plate) echo 6228 ;; *) echo 3000 ;; esac; }
for o in $OBJECTS; do
  SIZE=$(points_of $o)
  case $o in
  bowl)
    emit prep 0 "$P/bowl.ply" "" "${BIN}tec-synth --shape hemisphere -n 3000 --target x --seed 1 -o $P/bowl.ply --summary $P/bowl.ply.json -q"
    emit prep 1 "$P/bowl.h5" "$P/bowl.ply" "${BIN}tec-laplace $P/bowl.ply --eigs 200 $T -o $P/bowl.h5 --summary $P/bowl.json -q" ;;
  cup) emit prep 1 "$P/cup.h5" "" "${BIN}tec-laplace $DATA/cup_X.ply --voxel 0.003 -k 40 --eigs 200 $T -o $P/cup.h5 --summary $P/cup.json -q" ;;
  plate) emit prep 1 "$P/plate.h5" "" "${BIN}tec-laplace $DATA/plate_shapes.ply --voxel 0.003 -k 40 --eigs 200 $T -o $P/plate.h5 --summary $P/plate.json -q" ;;
  esac
  emit prep 2 "$P/$o.target.h5" "$P/$o.h5" "${BIN}tec-target $P/$o.h5 --red-full -o $P/$o.target.h5 --summary $P/$o.target.json -q"
done

# The comparison's own synthetic shapes: a sphere with two target caps at opposite poles
# (the starts lie between them) and a 20 cm plate with stripes 18 mm wide, 18 mm apart (wider
# than the 15 mm footprint: tec-synth --target stripes).
COMPARE_OBJECTS=""
if [ -n "$COMPARE_STARTS" ]; then
  COMPARE_OBJECTS="$OBJECTS caps stripes"
  SIZE=3000
  emit prep 0 "$P/caps.ply" "" "${BIN}tec-synth --shape sphere -n 3000 --seed 1 -o $P/caps.ply --summary $P/caps.ply.json -q"
  emit prep 0 "$P/stripes.ply" "" "${BIN}tec-synth --shape square -n 3000 --target stripes --target-size 0.09 --seed 1 -o $P/stripes.ply --summary $P/stripes.ply.json -q"
  for o in caps stripes; do
    emit prep 1 "$P/$o.h5" "$P/$o.ply" "${BIN}tec-laplace $P/$o.ply --eigs 200 $T -o $P/$o.h5 --summary $P/$o.json -q"
  done
  emit prep 2 "$P/caps.target.h5" "$P/caps.h5" "${BIN}tec-target $P/caps.h5 --disk 0.05,0,0,0.02 --disk -0.05,0,0,0.02 --distance graph -o $P/caps.target.h5 --summary $P/caps.target.json -q"
  emit prep 2 "$P/stripes.target.h5" "$P/stripes.h5" "${BIN}tec-target $P/stripes.h5 --red-full -o $P/stripes.target.h5 --summary $P/stripes.target.json -q"
fi

# Timing (Figs. 4-5): per cloud, the eigenbasis for each n_M against the factorization of
# the implicit step, then the cost per step of spectral diffusion (incremental, and the
# paper's formulation recomputed from scratch) against the implicit step. The agent radius
# is tec-cover's default 5 h: it covers the same number of points at every n_P.
nm_max=$(last $TIMING_NM)
timing_chain() { # cloud-stem start-options n_P
  c=$1
  for nm in $TIMING_NM; do
    emit timing 2 "$c.eigs$nm.h5" "$c.h5" "${BIN}tec-eigs $c.h5 -k $nm $T -o $c.eigs$nm.h5 --summary $c.eigs$nm.json -q"
  done
  emit timing 3 "$c.target.h5" "$c.eigs$nm_max.h5" "${BIN}tec-target $c.eigs$nm_max.h5 --red-full -o $c.target.h5 --summary $c.target.json -q"
  run="${BIN}tec-cover $c.target.h5 $2 --controller diffusion --alpha 10 --steps $TIMING_STEPS --lean $T"
  emit timing 4 "$c.implicit.h5" "$c.target.h5" "$run --heat implicit -o $c.implicit.h5 --summary $c.implicit.json -q"
  for nm in $TIMING_NM; do
    emit timing 4 "$c.spectral$nm.h5" "$c.target.h5" "$run --modes $nm -o $c.spectral$nm.h5 --summary $c.spectral$nm.json -q"
    if [ "$3" -le "$NAIVE_NP_MAX" ]; then
      emit timing 4 "$c.naive$nm.h5" "$c.target.h5" "$run --modes $nm --naive -o $c.naive$nm.h5 --summary $c.naive$nm.json -q"
    fi
  done
}
for np in $TIMING_NP; do
  SIZE=$np
  c="$OUT/timing/sphere/n$np"
  emit timing 0 "$c.ply" "" "${BIN}tec-synth --shape sphere -n $np --target x --seed 1 -o $c.ply --summary $c.ply.json -q"
  emit timing 1 "$c.h5" "$c.ply" "${BIN}tec-laplace $c.ply $T -o $c.h5 --summary $c.json -q"
  timing_chain "$c" "--start 0.05,0,0" "$np"
done
for v in $TIMING_VOXELS; do  # the plate voxel-filtered at several resolutions (as the paper's bunny)
  SIZE=8000  # 2,429 to 7,672 points from 5 to 1.5 mm
  c="$OUT/timing/plate/v$v"
  emit timing 1 "$c.h5" "" "${BIN}tec-laplace $DATA/plate_shapes.ply --voxel $v -k 40 $T -o $c.h5 --summary $c.json -q"
  timing_chain "$c" "--starts $DATA/plate_shapes.starts.csv --start-index 0" 0
done

# Coverage (Figs. 6-9): every object x n_M x alpha x start, the paper's limits.
for o in $OBJECTS; do
  SIZE=$(points_of $o)
  for nm in $COVER_NM; do for a in $COVER_ALPHA; do for s in $COVER_STARTS; do
    r="$OUT/coverage/$o/nm$nm-a$a-s$s"
    emit coverage 3 "$r.h5" "$P/$o.target.h5" "${BIN}tec-cover $P/$o.target.h5 --controller diffusion --modes $nm --alpha $a --starts $(starts $o) --start-index $s --radius $(radius $o) --v-max 0.003 --a-max 0.003 --steps $COVER_STEPS --lean $T -o $r.h5 --summary $r.json -q"
  done; done; done
done

# Closed loop: the dirt model (half the dirt under the footprint removed per step),
# re-measured every 100, 200, 500 steps or never; the paper's controller at alpha = 10, and
# tec's default controller (multiscale, alpha auto: "auto").
for o in $OBJECTS; do
  SIZE=$(points_of $o)
  for a in $CLOSED_ALPHA; do for pause in $CLOSED_PAUSE; do for s in $CLOSED_STARTS; do
    r="$OUT/closed/$o/a$a-pause$pause-s$s"
    opt=""
    [ "$pause" = none ] || opt="--pause $pause"
    [ "$a" = auto ] || opt="$opt --controller diffusion"
    emit closed 3 "$r.h5" "$P/$o.target.h5" "${BIN}tec-cover $P/$o.target.h5 --modes 200 --alpha $a --starts $(starts $o) --start-index $s --radius $(radius $o) --v-max 0.003 --a-max 0.003 --steps $CLOSED_STEPS --dirt-removal 0.5 $opt --lean $T -o $r.h5 --summary $r.json -q"
  done; done; done
done

# Comparison of controllers (issue 12): the diffusion controller at the paper's alpha = 10
# and at 100 (its advice for multimodal targets), SMC on the eigenbasis, and the greedy and
# random baselines; n_M = 200, the same starts and limits. Each run is tagged with its variant.
VARIANTS="default diffusion diffusion-a100 smc greedy random"
variant_options() {
  case $1 in
  default) echo "" ;;  # tec's default: multiscale, alpha auto
  diffusion-a100) echo "--controller diffusion --alpha 100" ;;
  *) echo "--controller $1 --alpha 10" ;;
  esac
}
for o in $COMPARE_OBJECTS; do
  SIZE=$(points_of $o)
  for v in $VARIANTS; do for s in $COMPARE_STARTS; do
    r="$OUT/compare/$o/$v-s$s"
    emit compare 3 "$r.h5" "$P/$o.target.h5" "${BIN}tec-cover $P/$o.target.h5 $(variant_options $v) --tag $v --modes 200 --starts $(starts $o) --start-index $s --radius $(radius $o) --v-max 0.003 --a-max 0.003 --steps 1000 --seed $((s + 1)) --lean $T -o $r.h5 --summary $r.json -q"
  done; done
done

# Robustness (issue 18): the coverage corpus, fourteen surfaces tec-synth makes (partial
# captures with open rims, holes, a box corner, a saddle, thin strips, closed surfaces, uneven
# density, outliers, a 10x scale) with targets small and far, in several patches, large and
# diffuse, and agent radii of 3 to 8 mean spacings; ten starts each, drawn on the same visible
# surface by tec-synth with their own seed. Split before any parameter was chosen: the `dev`
# half is what the defaults were tuned on, the `held` half only reported (docs/comparison.md).
# Limits: v_max = a_max = 0.4 r_a per step (the paper's 3 mm with r_a = 7.5 mm), 1000 steps.
#   robust_surface NAME -> half | tec-synth shape options | tec-target options | radius
robust_surface() {
  case $1 in
  cup-rim) echo "dev|--shape cylinder --radius 0.04 --height 0.1 --view -1,0,0 --noise 0.0005|--disk 0.028,0.028,0.092,0.01|5h" ;;
  bowl-rim) echo "dev|--shape hemisphere --radius 0.05 --noise 0.0003|--disk 0.045,0,-0.02,0.01|4h" ;;
  sphere-three) echo "dev|--shape sphere --radius 0.05|--disk 0,0,0.05,0.012 --disk 0.0433,0,-0.025,0.012 --disk -0.0217,-0.0375,-0.025,0.012|6h" ;;
  corner-two) echo "dev|--shape corner --size 0.1 --noise 0.0003|--disk 0,0.07,0.07,0.015 --disk 0.07,0,0.07,0.015|5h" ;;
  strip-ends) echo "dev|--shape strip --size 0.3 --width 0.04 -n 2500|--disk -0.13,0,0,0.02 --disk 0.13,0,0,0.02|3h" ;;
  plate-holes) echo "dev|--shape square --size 0.2 -n 3500 --sampling uneven --uneven-ratio 4 --holes 4 --hole-radius 0.015|--gaussian 0.04,0.03,0,0.03|8h" ;;
  torus-small) echo "dev|--shape torus --radius 0.02 --tube-radius 0.007|--disk 0.013,0,0,0.004|4h" ;;
  cylinder-outliers) echo "held|--shape cylinder --radius 0.05 --height 0.12 --view 0,-1,0 --noise 0.001 --outliers 0.02|--disk 0,0.05,0.02,0.01 --disk 0.035,0.035,0.1,0.01 --disk -0.045,0.02,0.06,0.01|5h" ;;
  saddle-corner) echo "held|--shape saddle --size 0.16 --radius 0.1|--disk 0.07,0.07,0,0.012|6h" ;;
  sphere-big) echo "held|--shape sphere --radius 0.5 --view 0,0,-1 --noise 0.005|--disk 0.354,0,0.354,0.1|5h" ;;
  bowl-holes) echo "held|--shape hemisphere --radius 0.06 --holes 3 --hole-radius 0.01 --target stripes --target-size 0.04 -n 3500|--red-full|3h" ;;
  torus-top) echo "held|--shape torus --radius 0.05 --tube-radius 0.025 --view 0,0,-1 -n 3500|--disk 0.05,0,0.025,0.012 --disk -0.05,0,0.025,0.012|7h" ;;
  disk-uneven) echo "held|--shape disk --radius 0.08 --sampling uneven --uneven-ratio 6|--gaussian -0.04,0,0,0.03 --disk 0.05,0.03,0,0.01|4h" ;;
  band) echo "held|--shape cylinder --radius 0.06 --height 0.03|--disk 0.06,0,0.015,0.012 --disk -0.06,0,0.015,0.012|3h" ;;
  # A second held-out half, chosen after the first was reported once (two of its surfaces
  # failed) and before the change that answered it: blind to that change (docs/comparison.md).
  bowl-two) echo "held2|--shape hemisphere --radius 0.07|--disk 0.065,0,-0.02,0.012 --disk -0.065,0,-0.02,0.012|4h" ;;
  tube-three) echo "held2|--shape cylinder --radius 0.04 --height 0.04|--disk 0.04,0,0.02,0.008 --disk -0.02,0.0346,0.02,0.008 --disk -0.02,-0.0346,0.02,0.008|4h" ;;
  plate-corners) echo "held2|--shape square --size 0.25 --sampling uneven --uneven-ratio 3|--disk 0.1,0.1,0,0.018 --disk -0.1,0.1,0,0.018 --disk 0.1,-0.1,0,0.018 --disk -0.1,-0.1,0,0.018|5h" ;;
  torus-mixed) echo "held2|--shape torus --radius 0.06 --tube-radius 0.02|--gaussian 0.08,0,0,0.02 --disk -0.08,0,0,0.015|5h" ;;
  saddle-outliers) echo "held2|--shape saddle --size 0.2 --radius 0.15 --outliers 0.01 --noise 0.0005|--disk 0.08,0.08,0,0.015 --disk -0.08,-0.08,0,0.015|5h" ;;
  strip-three) echo "held2|--shape strip --size 0.4 --width 0.05|--disk -0.17,0,0,0.015 --disk 0,0,0,0.015 --disk 0.17,0,0,0.015|4h" ;;
  sphere-small) echo "held2|--shape sphere --radius 0.02 --view 1,0,0 --noise 0.0002|--disk -0.02,0,0,0.005 --disk -0.0141,0.0141,0,0.005|5h" ;;
  esac
}
ROBUST_SURFACES="cup-rim bowl-rim sphere-three corner-two strip-ends plate-holes torus-small cylinder-outliers saddle-corner sphere-big bowl-holes torus-top disk-uneven band bowl-two tube-three plate-corners torus-mixed saddle-outliers strip-three sphere-small"
robust_options() {
  case $1 in
  default) echo "" ;;
  tec-0.1) echo "--preset tec-0.1" ;;
  diffusion-a10) echo "--controller diffusion --alpha 10" ;;
  *) echo "--controller $1" ;;
  esac
}
field() { echo "$1" | cut -d'|' -f"$2"; }
if [ -n "$ROBUST_STARTS" ]; then
  k=0
  for o in $ROBUST_SURFACES; do
    k=$((k + 1))
    d=$(robust_surface $o)
    half=$(field "$d" 1) shape=$(field "$d" 2) tgt=$(field "$d" 3) rad=$(field "$d" 4)
    q="$P/robust/$o"
    n="-n 3000" SIZE=3000
    case $shape in *" -n "*) n="" SIZE=$(echo "$shape" | sed 's/.*-n \([0-9]*\).*/\1/') ;; esac
    emit prep 0 "$q.ply" "" "${BIN}tec-synth $shape $n --seed $((40 + k)) -o $q.ply --summary $q.ply.json -q"
    # The starts: ten points of the same (clean, visible) surface, a seed of their own.
    starts_shape=$(echo "$shape" | sed -e 's/--noise [^ ]*//' -e 's/--outliers [^ ]*//' -e 's/--holes [^ ]*//' -e 's/--hole-radius [^ ]*//' -e 's/--sampling [^ ]*//' -e 's/--uneven-ratio [^ ]*//' -e 's/--target [^ ]*//' -e 's/--target-size [^ ]*//' -e 's/-n [0-9]*//')
    emit prep 0 "$q.starts.csv" "" "${BIN}tec-synth $starts_shape -n 10 --seed $((140 + k)) -o $q.starts.csv --summary $q.starts.json -q"
    emit prep 1 "$q.h5" "$q.ply" "${BIN}tec-laplace $q.ply --eigs 200 $T -o $q.h5 --summary $q.json -q"
    # The corpus's targets as they were fixed: disks by graph distance (tec-target's default until
    # the heat method became it), so its results stay comparable run to run.
    emit prep 2 "$q.target.h5" "$q.h5" "${BIN}tec-target $q.h5 $tgt --distance graph -o $q.target.h5 --summary $q.target.json -q"
    for v in $ROBUST_VARIANTS; do for s in $ROBUST_STARTS; do
      r="$OUT/robust/$half/$o/$v-s$s"
      emit robust 3 "$r.h5" "$q.target.h5 $q.starts.csv" "${BIN}tec-cover $q.target.h5 $(robust_options $v) --tag $v --modes 200 --starts $q.starts.csv --start-index $s --radius $rad --v-max 0.4r --a-max 0.4r --steps 1000 --seed $((s + 1)) --lean $T -o $r.h5 --summary $r.json -q"
    done; done
  done
fi

# Figures and tables (level 9: after every run).
timing_targets() { # family
  fam=$1
  for np in $TIMING_NP; do [ "$fam" = sphere ] && printf '%s ' "$OUT/timing/sphere/n$np"; done
  for v in $TIMING_VOXELS; do [ "$fam" = plate ] && printf '%s ' "$OUT/timing/plate/v$v"; done
}
families="sphere"
[ -n "$TIMING_VOXELS" ] && families="sphere plate"
for fam in $families; do
  deps=""
  for c in $(timing_targets $fam); do
    deps="$deps $c.implicit.h5"
    for nm in $TIMING_NM; do deps="$deps $c.eigs$nm.h5 $c.spectral$nm.h5"; done
  done
  deps=${deps# }
  collect="${BIN}tec-collect $OUT/timing/$fam --x points --log-x --log-y --xlabel 'points n_P' -q"
  emit figures 9 "$F/fig4-$fam.png" "$deps" "$collect --where 'timings.eigs_s|timings.factorize_s' --y timings.factorize_s=factorization --y timings.eigs_s=eigenbasis --first-y --series k --ylabel 'preprocessing (s)' --title 'Fig. 4 ($fam): eigenbasis against sparse factorization' --plot $F/fig4-$fam.png --table $F/fig4-$fam.csv --columns points,k,timings.eigs_s,timings.factorize_s"
  emit figures 9 "$F/fig5-$fam.png" "$deps" "$collect --where 'parameters.naive=true|parameters.heat=implicit' --y us_per_step_loop --series parameters.heat,modes --ylabel 'time per step (us)' --title 'Fig. 5 ($fam): spectral diffusion (paper formulation) against implicit' --plot $F/fig5-$fam.png --table $F/fig5-$fam.csv --columns points,parameters.heat,modes,parameters.naive,us_per_step_loop,timings.setup_s,timings.factorize_s"
  emit figures 9 "$F/fig5-incremental-$fam.png" "$deps" "$collect --where parameters.naive=false --y us_per_step_loop --series parameters.heat,modes --ylabel 'time per step (us)' --title 'Fig. 5 ($fam): incremental spectral source against implicit' --plot $F/fig5-incremental-$fam.png --table $F/fig5-incremental-$fam.csv --columns points,parameters.heat,modes,us_per_step_loop,timings.setup_s"
done
for o in $OBJECTS; do
  SIZE=$(points_of $o)
  runs=""
  for nm in $COVER_NM; do for a in $COVER_ALPHA; do for s in $COVER_STARTS; do runs="$runs $OUT/coverage/$o/nm$nm-a$a-s$s.h5"; done; done; done
  runs=${runs# }
  ev="${BIN}tec-eval $runs --metric epsilon_p -q"
  emit figures 9 "$F/fig7-$o.png" "$runs" "$ev --group-by modes --box $F/fig7-$o.png --box-by modes --title 'Fig. 7 ($o): epsilon_p after $COVER_STEPS steps against n_M' --csv $F/fig7-$o.csv --summary $F/fig7-$o.json"
  emit figures 9 "$F/fig8-$o.png" "$runs" "$ev --group-by alpha --box $F/fig8-$o.png --box-by alpha --title 'Fig. 8 ($o): epsilon_p after $COVER_STEPS steps against alpha' --csv $F/fig8-$o.csv --summary $F/fig8-$o.json"
  emit figures 9 "$F/grid-$o.json" "$runs" "$ev --group-by modes,alpha --csv $F/grid-$o.csv --summary $F/grid-$o.json"
  best=""
  for s in $COVER_STARTS; do best="$best $OUT/coverage/$o/nm$FIG9_NM-a$FIG9_ALPHA-s$s.h5"; done
  best=${best# }
  emit figures 9 "$F/fig9-$o.png" "$best" "${BIN}tec-eval $best --metric epsilon_p -q --plot $F/fig9-$o.png --title 'Fig. 9 ($o): n_M = $FIG9_NM, alpha = $FIG9_ALPHA, $(echo $COVER_STARTS | wc -w) starts' --csv $F/fig9-$o.csv --summary $F/fig9-$o.json"
  # Fig. 6: the smallest basis with the slowest diffusion, the recommended pair, and the
  # recommended basis with the fastest diffusion; the first start.
  nm0=$(echo $COVER_NM | cut -d' ' -f1) a0=$(echo $COVER_ALPHA | cut -d' ' -f1) s0=$(echo $COVER_STARTS | cut -d' ' -f1)
  for pair in "$nm0 $a0" "$FIG9_NM $FIG9_ALPHA" "$FIG9_NM $(last $COVER_ALPHA)"; do
    set -- $pair
    r="$OUT/coverage/$o/nm$1-a$2-s$s0.h5"
    emit figures 9 "$F/fig6-$o-nm$1-a$2.png" "$r" "${BIN}tec-eval $r -q --render $F/fig6-$o-nm$1-a$2.png --color-by p --title 'Fig. 6 ($o): n_M = $1, alpha = $2, r_a = $(radius $o) m'"
  done
  for a in $CLOSED_ALPHA; do
    cl=""
    for pause in $CLOSED_PAUSE; do for s in $CLOSED_STARTS; do cl="$cl $OUT/closed/$o/a$a-pause$pause-s$s.h5"; done; done
    cl=${cl# }
    emit figures 9 "$F/closed-$o-a$a.png" "$cl" "${BIN}tec-eval $cl --metric dirt --group-by pause -q --plot $F/closed-$o-a$a.png --title 'Closed loop ($o, alpha $a): remaining dirt, re-measured every N steps (0: never)' --csv $F/closed-$o-a$a.csv --summary $F/closed-$o-a$a.json"
  done
done
# The comparison: per object, epsilon_p over time and its final value per variant, and the
# first start's path of each; over every object, the table of docs/comparison.md.
# One object of a study: epsilon_p over time per variant (with its CSV; EXTRA: more tec-eval
# options) and each variant's path from the first start. Sets object_runs.
#   object_figures STUDY OBJECT RUN-DIR TITLE VARIANTS STARTS [EXTRA]
object_figures() {
  object_runs=""
  for v in $5; do for s in $6; do object_runs="$object_runs $3/$v-s$s.h5"; done; done
  object_runs=${object_runs# }
  emit figures 9 "$F/$1-$2.png" "$object_runs" "${BIN}tec-eval $object_runs --metric epsilon_p --group-by tag -q --plot $F/$1-$2.png ${7:-}--title '$4, $(echo $6 | wc -w) starts' --csv $F/$1-$2.csv"
  s0=$(echo $6 | cut -d' ' -f1)
  for v in $5; do
    emit figures 9 "$F/$1-path-$2-$v.png" "$3/$v-s$s0.h5" "${BIN}tec-eval $3/$v-s$s0.h5 -q --render $F/$1-path-$2-$v.png --color-by p --title '$v ($2, start $s0)'"
  done
}
all_compare=""
for o in $COMPARE_OBJECTS; do
  SIZE=$(points_of $o)
  object_figures compare "$o" "$OUT/compare/$o" "Controllers ($o): epsilon_p, n_M = 200" "$VARIANTS" "$COMPARE_STARTS" \
    "--box $F/compare-box-$o.png --box-by tag --summary $F/compare-$o.json "
  all_compare="$all_compare $object_runs"
done
if [ -n "$all_compare" ]; then
  all_compare=${all_compare# }
  emit figures 9 "$F/compare.md" "$all_compare" "${BIN}tec-eval $all_compare --metric epsilon_p --group-by dir,tag --goal $COMPARE_GOAL -q --table $F/compare.md --summary $F/compare.json"
  emit figures 9 "$F/compare.csv" "$all_compare" "${BIN}tec-eval $all_compare --metric epsilon_p --group-by dir,tag --goal $COMPARE_GOAL -q --table $F/compare.csv"
fi
# Robustness: per half, the table over surfaces and variants (success = epsilon_p <= 0.6
# within the 1000 steps, "reached"), and per surface the epsilon_p curves and the first
# start's path of each variant.
if [ -n "$ROBUST_STARTS" ]; then
  for half in dev held held2; do
    hr=""
    for o in $ROBUST_SURFACES; do
      [ "$(field "$(robust_surface $o)" 1)" = $half ] || continue
      object_figures robust "$o" "$OUT/robust/$half/$o" "Robustness ($half: $o): epsilon_p" "$ROBUST_VARIANTS" "$ROBUST_STARTS"
      hr="$hr $object_runs"
    done
    hr=${hr# }
    emit figures 9 "$F/robust-$half.md" "$hr" "${BIN}tec-eval $hr --metric epsilon_p --group-by dir,tag --goal 0.6 -q --table $F/robust-$half.md --summary $F/robust-$half.json"
    emit figures 9 "$F/robust-$half.csv" "$hr" "${BIN}tec-eval $hr --metric epsilon_p --group-by dir,tag --goal 0.6 -q --table $F/robust-$half.csv"
  done
fi
# The results index: every run's summary.
dirs="$P $OUT/timing $OUT/coverage"
[ -n "$CLOSED_PAUSE" ] && dirs="$dirs $OUT/closed"
[ -n "$COMPARE_STARTS" ] && dirs="$dirs $OUT/compare"
[ -n "$ROBUST_STARTS" ] && dirs="$dirs $OUT/robust"
emit figures 9 "$OUT/index.json" "${ALL_RUNS# }" "${BIN}tec-collect $dirs --index $OUT/index.json --table $OUT/index.csv --columns dir,file,tool,points,steps,epsilon,timings.total_s -q"
