#!/usr/bin/env bash
# CI's short, seeded fuzz of every target (~25 s each, under 3 minutes in all) with the
# Python of .venv/ (tools/setup.sh), installing atheris (the package's `fuzz` extra) when
# it is missing. Fails when a target crashes.
set -euo pipefail
cd "$(dirname "$0")/../.."
PY="${PYTHON:-.venv/bin/python}"
"$PY" -c 'import atheris' 2>/dev/null || "$PY" -m pip install --quiet "atheris>=2.3"
exec "$PY" tools/fuzz/run.py --seconds "${FUZZ_SECONDS:-25}" --seed 1 --target all
