#!/usr/bin/env bash
# Installs what APPLD needs on Debian 12, builds the C++ library with its tests (build/),
# and installs the Python package with its test and lint extras into a virtual
# environment at .venv/ (the package builds its own copy of the library inside it).
# Nothing goes into the system Python: Debian's is externally managed (PEP 668). The
# environment is made by the first python3 on PATH (Debian's or any other >= 3.11), or by
# $PYTHON when set.
set -euo pipefail
cd "$(dirname "$0")/.."

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake ninja-build pkg-config clang-format \
  libopencv-imgproc-dev libgtest-dev nlohmann-json3-dev \
  libasan8 libubsan1 libtsan2 \
  python3-venv python3-dev \
  python3-rosbag python3-sensor-msgs python3-nav-msgs python3-geometry-msgs >/dev/null

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build

PYTHON="${PYTHON:-python3}"
if ! "$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 11))'; then
  echo "setup: $("$PYTHON" --version 2>&1) is too old; APPLD needs Python >= 3.11 (set PYTHON=...)" >&2
  exit 1
fi
# A .venv made by another interpreter (or a moved checkout) is rebuilt, not reused.
if [ -x .venv/bin/python ] && ! .venv/bin/python -c 'import sys' 2>/dev/null; then rm -rf .venv; fi
if [ ! -x .venv/bin/python ]; then "$PYTHON" -m venv .venv; fi
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet "./python[test,lint]"
