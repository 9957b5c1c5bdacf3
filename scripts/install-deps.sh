#!/bin/sh
# Installs every Debian 12 package tec needs to build, test and fuzz. Uses sudo only when not root.
set -eu
PACKAGES="build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libsuitesparse-dev libopenblas0-serial libopenblas-serial-dev libpcl-dev libassimp-dev libcli11-dev nlohmann-json3-dev
  libhdf5-dev libnanoflann-dev libstb-dev libcairo2-dev liburdfdom-dev liborocos-kdl-dev
  librosbag-storage-dev libsensor-msgs-dev libgeometry-msgs-dev libtrajectory-msgs-dev libnav-msgs-dev libsqlite3-dev libzstd-dev liblz4-dev fonts-dejavu-core poppler-utils
  googletest libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev libomp-14-dev
  python3 python3-h5py python3-scipy python3-numpy python3-open3d python3-rosbag python3-sensor-msgs python3-geometry-msgs python3-trajectory-msgs python3-nav-msgs
  procps munge slurmctld slurmd slurm-client chromium"
# tec-view's viewer is bundled from npm packages at build time: Debian's node and npm unless the
# machine has its own (a NodeSource node ships its npm; Debian's npm package would conflict).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES="$PACKAGES nodejs npm"
fi
if [ "$(id -u)" -eq 0 ]; then
  SUDO=""
elif command -v sudo >/dev/null 2>&1; then
  SUDO="sudo"
else
  echo "install-deps.sh: not root and no sudo: run as root, or install: $PACKAGES" >&2
  exit 1
fi
# Skip apt entirely when everything is there already (repeat runs, CI on a prepared machine).
missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "install-deps.sh: installing$missing" >&2
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -q
  # dpkg's fsync after every file is most of the time of 1,400 new packages; a machine that
  # loses power mid-install reinstalls them either way.
  # shellcheck disable=SC2086  # word splitting of the package list is intended
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    -o Dpkg::Options::=--force-unsafe-io $missing
fi
