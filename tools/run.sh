#!/usr/bin/env bash
# Set-up (tools/setup.sh), then the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
python3 -m appld demo -o out
