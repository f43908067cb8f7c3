#!/usr/bin/env bash
# The linters, after tools/setup.sh: ruff (lint and format, configured in
# python/pyproject.toml) and clang-format (.clang-format). Fails on any finding; prints
# what to run to fix it.
set -euo pipefail
cd "$(dirname "$0")/.."
status=0
.venv/bin/ruff check --config python/pyproject.toml python tools || status=1
.venv/bin/ruff format --check --config python/pyproject.toml python tools || status=1
mapfile -t cxx < <(git ls-files 'cpp/*.hpp' 'cpp/*.cpp' 'cpp/*.h' 'examples/*.cpp' 'tools/*.cpp' 'tools/*.hpp')
clang-format --dry-run --Werror "${cxx[@]}" || status=1
if [ "$status" -ne 0 ]; then
  echo "lint: findings above. Fix with: .venv/bin/ruff check --fix --config python/pyproject.toml python tools;" \
       ".venv/bin/ruff format --config python/pyproject.toml python tools; clang-format -i \$(git ls-files 'cpp/*.[ch]pp' 'cpp/*.h' 'examples/*.cpp' 'tools/*.cpp')" >&2
fi
exit "$status"
