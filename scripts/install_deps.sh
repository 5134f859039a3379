#!/usr/bin/env bash
# The one list of Debian packages roverhm needs to build, test and plot.
# Installs only what is missing; safe to run repeatedly. Needs root (or sudo).
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config git
  lld                      # faster links of the test executables (optional: CMake falls back)
  libsundials-dev          # CVODE (BDF + Newton), dense/band/KLU linear solvers
  libeigen3-dev            # dense linear algebra in the physics kernels
  libceres-dev             # calibration fits
  libnlopt-cxx-dev         # threshold tuning
  libgtest-dev libgmock-dev # unit tests
  libbenchmark-dev         # micro-benchmarks
  libyaml-cpp-dev          # configs and study files
  nlohmann-json3-dev       # summary.json
  libcli11-dev             # command line
  libgdal-dev gdal-bin     # HiRISE PDS3 / GeoTIFF DTMs
  gnuplot-nox              # PNG/SVG figures
  librandom123-dev         # counter-based RNG (Philox)
  libsqlite3-dev           # Monte Carlo result store
  libopenmpi-dev openmpi-bin # Monte Carlo scale-out (mpirun)
  # ROS 1 bags in monitor/identify (studies/rosbag): the rosbag::Bag API and the messages it
  # decodes. librosbag-storage-dev, not librosbag-dev: the bag file API without the recorder and
  # player, which would add roscpp and about 25 more packages.
  librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libstd-msgs-dev libgeometry-msgs-dev
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
