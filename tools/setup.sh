#!/usr/bin/env bash
# Installs everything APPLD needs on Debian 12 with Python 3.11, builds the C++ library
# with its tests (build/), and installs the Python package (which builds its own copy
# of the library inside the package).
set -euo pipefail
cd "$(dirname "$0")/.."

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake ninja-build pkg-config \
  libeigen3-dev libopencv-imgproc-dev libgtest-dev nlohmann-json3-dev \
  python3-rosbag python3-sensor-msgs python3-nav-msgs python3-geometry-msgs >/dev/null

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build

python3 -m pip install --quiet --upgrade pip
python3 -m pip install --quiet "./python[test]"
