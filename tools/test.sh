#!/usr/bin/env bash
# Set-up (tools/setup.sh), then every test: the C++ suite through CTest and the Python
# suite through pytest (in .venv/) against the installed package. Fails when a test fails
# or when no test ran.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
(cd build && ctest --output-on-failure --no-tests=error -j2)
.venv/bin/python -m pytest -q python/tests
