#!/usr/bin/env bash
# CI's short, seeded fuzz of every target (20 s each, under 3 minutes in all with the
# seed corpora) with the Python of .venv/ (tools/setup.sh). Installs the `fuzz` extra's
# requirements first: its own packages only, since `pip install './python[fuzz]'` would
# rebuild the C++ library that the set-up has installed already. Fails when a target
# crashes, hangs (20 s on one input) or raises anything but the project's own errors.
set -euo pipefail
cd "$(dirname "$0")/../.."
PY="${PYTHON:-.venv/bin/python}"
mapfile -t extra < <("$PY" - <<'PYEOF'
import tomllib

with open("python/pyproject.toml", "rb") as f:
    extra = tomllib.load(f)["project"]["optional-dependencies"]["fuzz"]
print("\n".join(r for r in extra if not r.startswith("appld")))
PYEOF
)
"$PY" -m pip install --quiet "${extra[@]}"
start=$(date +%s)
status=0
"$PY" tools/fuzz/run.py --seconds "${FUZZ_SECONDS:-20}" --seed 1 --target all || status=$?
echo "fuzz: $(( $(date +%s) - start )) s"
exit "$status"
