#!/usr/bin/env bash
# Counts the instructions one build's replay executes, under valgrind's callgrind: a
# figure that does not drift with the machine's load, for changes too small for the
# timings to show (this VM offers no hardware counters). Counted are the instructions
# inside appld::replay for bench_replay_dwa's warm-up and one timed evaluation of the
# case (so the first evaluation's MapGrid builds are in it), nothing of the cache build.
# Valgrind runs the code ~50x slower: the defaults on the whole maze demo take ~20 s.
#
#   tools/bench/replay_instructions.sh BUILD DEMO.bin [defaults|dense] [SECONDS]
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 BUILD DEMO.bin [defaults|dense] [SECONDS]" >&2
  exit 2
fi
build=$1 demo=$2 case=${3:-defaults} seconds=${4:-1e9}
command -v valgrind >/dev/null || { echo "valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }
[ -x "$build/bench_replay_dwa" ] || { echo "$build/bench_replay_dwa not found" >&2; exit 2; }
[ -r "$demo" ] || { echo "cannot read $demo" >&2; exit 2; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT
APPLD_BENCH_ONLY=fast APPLD_BENCH_CASE=$case APPLD_BENCH_T1=$seconds \
  valgrind --tool=callgrind --toggle-collect='appld::replay(*' --callgrind-out-file="$out" \
  "$build/bench_replay_dwa" "$demo" 1 2>&1 |
  awk -v c="$case" '/^(defaults|dense)/ { for (i = 1; i < NF; i++) if ($i == "loss") print c ": loss " $(i + 1) }
    /Collected/ { print "instructions in replay(): " $4 }'
