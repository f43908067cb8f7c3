#!/usr/bin/env bash
# Set-up (tools/setup.sh), then the main job (both of the paper's experiments; out/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
.venv/bin/python -m appld reproduce -o out
