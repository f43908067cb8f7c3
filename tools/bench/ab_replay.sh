#!/usr/bin/env bash
# Compares the replay speed of two builds on this machine, whose speed drifts by 20-50 %
# between runs: `build/bench_replay_dwa` of each build runs in turn, ROUNDS times, and
# the smallest time of each build and case is printed. Alternating puts both builds
# under the same drift, and the minimum filters out the rounds a neighbour slowed down:
# on an otherwise idle machine a build compared with itself agreed within 1.3 %, where
# single runs differ by 20 % and more. Not beside other work: with a CI run beside it the
# same comparison gave 95 against 54 ms.
#
#   tools/bench/ab_replay.sh BUILD_A BUILD_B DEMO.bin [ROUNDS] [SECONDS]
#
# DEMO.bin: `.venv/bin/python tools/bench/dump_demo.py OUT/jackal_maze_demo.npz DEMO.bin`.
# SECONDS replays only the first seconds of the demonstration (default: all of it).
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 BUILD_A BUILD_B DEMO.bin [ROUNDS] [SECONDS]" >&2
  exit 2
fi
a=$1 b=$2 demo=$3 rounds=${4:-5} seconds=${5:-1e9}
for build in "$a" "$b"; do
  if [ ! -x "$build/bench_replay_dwa" ]; then
    echo "$build/bench_replay_dwa not found: build the bench_replay_dwa target there" >&2
    exit 2
  fi
done
[ -r "$demo" ] || { echo "cannot read $demo" >&2; exit 2; }
for _ in $(seq "$rounds"); do
  for build in "$a" "$b"; do
    APPLD_BENCH_ONLY=fast APPLD_BENCH_T1=$seconds "$build/bench_replay_dwa" "$demo" 1 |
      awk -v build="$build" '/^(defaults|dense)/ {
        for (i = 1; i < NF; i++) if ($(i + 1) == "ms") { print build, $1, $i; break } }'
  done
done | awk '{ key = $1 " " $2; if (!(key in best) || $3 < best[key]) best[key] = $3 }
  END { for (key in best) print key, best[key], "ms" }' | sort
