#!/bin/sh
# cmake --install to a prefix, then the prefix moved elsewhere: the tools still find their
# data (the robot model, relative to the executable), and a program outside tec builds against
# the library with find_package(tec) and with pkg-config.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -eu
build=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/first" >/dev/null
mv "$work/first" "$work/moved"
p=$work/moved
fail() { echo "test_install: $*" >&2; exit 1; }

# Nothing but what a user runs: no viewer sources or npm manifests.
[ ! -e "$p/share/tec/view" ] || fail "share/tec/view was installed"
[ -f "$p/share/tec/robots/panda.urdf" ] || fail "no robots/panda.urdf"
# One manual page per installed tool, and none for a tool this build did not make (tec-bag).
for t in "$p"/bin/tec-*; do [ -f "$p/share/man/man1/${t##*/}.1" ] || fail "no man page for ${t##*/}"; done
for m in "$p"/share/man/man1/*.1; do
  t=${m##*/}
  [ -x "$p/bin/${t%.1}" ] || fail "man page $t installed without its tool"
done
[ -f "$p/share/man/man5/tec-formats.5" ] || fail "no tec-formats(5)"

# A run from the moved tree, with the build tree's share out of reach (TEC_SHARE unset).
unset TEC_SHARE
cd "$work"
b=$p/bin
"$b/tec-synth" -o s.ply -n 3000 --shape cylinder --radius 0.05 --height 0.12 --target x
"$b/tec-laplace" s.ply -o l.h5 --eigs 30 -q
"$b/tec-target" l.h5 -o t.h5 --red-full -q
"$b/tec-cover" t.h5 --start 0.05,0,0.06 --radius 0.0075 --v-max 0.003 --a-max 0.003 --steps 4 -o c.h5 -q
"$b/tec-track" simulate --cover c.h5 -o log.h5 --json > sim.json || fail "tec-track simulate failed from the moved prefix"
grep -q "\"robot\": \"$p/share/tec/robots/panda.urdf\"" sim.json ||
  fail "tec-track did not take the robot next to itself: $(grep '"robot"' sim.json)"
if [ -x "$b/tec-view" ]; then
  "$b/tec-view" c.h5 -o c.html
  grep -q "three" c.html || fail "tec-view's page has no viewer"
fi
# PCD through the module installed beside the tools (lib/tec/tec-pcd.so), not the build tree's.
if [ -f "$p/lib/tec/tec-pcd.so" ]; then
  LD_DEBUG=files "$b/tec-convert" s.ply -o s.pcd 2>ld.log || fail "tec-convert to PCD failed from the moved prefix"
  grep -q "file=$p/lib/tec/tec-pcd.so" ld.log || fail "the PCD module was not loaded from the moved prefix: $(grep tec-pcd ld.log | head -1)"
  [ "$("$b/tec-info" --json s.pcd | grep '^  "points"')" = "$("$b/tec-info" --json s.ply | grep '^  "points"')" ] ||
    fail "the PCD round trip lost points"
fi
# Meshes through the mesh module installed beside the tools (lib/tec/tec-mesh.so).
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' > m.off
LD_DEBUG=files "$b/tec-info" m.off 2>ld.log >/dev/null || fail "tec-info on a mesh failed from the moved prefix"
grep -q "file=$p/lib/tec/tec-mesh.so" ld.log || fail "the mesh module was not loaded from the moved prefix: $(grep tec-mesh ld.log | head -1)"
# The help names the installed robot, not the build machine's paths.
"$b/tec-track" simulate --help | grep -q "$p/share/tec/robots/panda.urdf" || fail "--help does not show the moved robot path"

# find_package(tec COMPONENTS laplace spectral coverage) from the moved prefix: builds without
# CLI11 or Cairo (CLI11 is made unfindable; neither is on the link line or among the libraries
# the program loads).
cmake -S "$src/tests/install/consumer" -B cmake-consumer -DCMAKE_PREFIX_PATH="$p" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON >cmake-consumer.log 2>&1 ||
  { cat cmake-consumer.log; fail "find_package(tec COMPONENTS laplace spectral coverage) failed"; }
cmake --build cmake-consumer >>cmake-consumer.log 2>&1 || { cat cmake-consumer.log; fail "the find_package consumer did not build"; }
link=cmake-consumer/CMakeFiles/consumer.dir/link.txt
grep -q "libtec_coverage.a" "$link" || fail "the consumer's link line has no tec_coverage: $(cat "$link")"
! grep -qiE "cairo|CLI11|libtec_plot|libtec_cli|libtec_commands" "$link" || fail "the consumer links more than its floors: $(cat "$link")"
! ldd ./cmake-consumer/consumer | grep -qi cairo || fail "the consumer loads Cairo"
./cmake-consumer/consumer || fail "the find_package consumer gave a wrong Laplacian, spectrum or coverage"

# pkg-config from the moved prefix: the three floors' modules, then the whole library (tec).
PKG_CONFIG_PATH=$p/lib/pkgconfig
export PKG_CONFIG_PATH
[ "$(pkg-config --modversion tec)" = "$("$b/tec-info" --version | awk '{print $NF}')" ] || fail "tec.pc's version is not the tools'"
! pkg-config --libs tec-laplace tec-spectral tec-coverage | grep -qiE "cairo|CLI11|tec_plot" ||
  fail "tec-coverage.pc asks for more than its floors: $(pkg-config --libs tec-coverage)"
for modules in "tec-laplace tec-spectral tec-coverage" tec; do
  # shellcheck disable=SC2046,SC2086
  c++ -std=c++17 -O1 -o pc-consumer "$src/tests/install/consumer/main.cpp" $(pkg-config --cflags --libs $modules) ||
    fail "the pkg-config consumer ($modules) did not build"
  ./pc-consumer || fail "the pkg-config consumer ($modules) gave a wrong result"
done
echo "test_install: ok"
