#!/usr/bin/env bash
# The sanitizer stage, after tools/setup.sh (it uses .venv/): the C++ library and its tests
# built again with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/), CTest and
# the quick Python tier against that build; then a ThreadSanitizer build (build-tsan/)
# running the tests that use threads. Any finding fails the stage. Prints each part's time.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

timings=()
part() {
  local name=$1 start=$SECONDS
  shift
  echo "== sanitize: $name"
  "$@"
  timings+=("$(printf '%-14s %4d s' "$name" $((SECONDS - start)))")
}

build() {
  # -O1 -g1: instrumented GoogleTest files compile several times slower at -O2 -g, and
  # line tables are all a report's stack needs. Only the library and its tests: the
  # benchmarks are not run here.
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DAPPLD_SANITIZE="$2" >/dev/null
  cmake --build "$1" -j2 --target appld_tests
}

# CPython is not instrumented, so the sanitizer's runtime must be loaded before it, not
# with the library when cffi opens it.
libasan=$(gcc -print-file-name=libasan.so)
libtsan=$(gcc -print-file-name=libtsan.so)
libstdcxx=$(gcc -print-file-name=libstdc++.so)
for lib in "$libasan" "$libtsan" "$libstdcxx"; do
  # gcc prints the bare name when it has no such file.
  if [ ! -e "$lib" ]; then
    echo "sanitize: gcc has no $lib (tools/setup.sh installs libasan8, libubsan1, libtsan2)" >&2
    exit 1
  fi
done
export UBSAN_OPTIONS=print_stacktrace=1
# The checkout's Python package, the same sources as the C++ just built, whatever version
# .venv has installed.
export PYTHONPATH="$root/python"
asan_options=check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1

asan_ctest() {
  (cd build-asan && ASAN_OPTIONS=$asan_options ctest --output-on-failure --no-tests=error -j2)
}

asan_pytest() {
  # LeakSanitizer is off for Python alone: CPython does not free everything it allocated
  # before exit (`import numpy` by itself reports 53 leaked blocks), so every run would
  # fail on leaks that are not the library's. The library's own are caught by CTest above. PYTHONMALLOC=malloc
  # hands every Python allocation to ASan, so a C read past a Python buffer is caught.
  # libstdc++ is preloaded too: ASan finds the __cxa_throw it wraps when it starts, and
  # CPython does not link libstdc++, so the first C++ exception in any extension (the
  # library's, matplotlib's) would stop the run.
  (cd /tmp && ASAN_OPTIONS=$asan_options:detect_leaks=0 PYTHONMALLOC=malloc \
    LD_PRELOAD="$libasan $libstdcxx" APPLD_LIBRARY="$root/build-asan" \
    "$root/.venv/bin/python" -m pytest -q -p no:cacheprovider -m "not slow" "$root/python/tests")
}

tsan_tests() {
  # A C++ test that uses threads says Thread in its name; the others cannot race.
  (cd build-tsan && ctest --output-on-failure --no-tests=error -j2 -R Thread)
  # A tune on two worker threads against one on one: replays and closed-loop validation
  # calling the library from both threads at once. numpy's OpenBLAS (fitting the
  # classifier) is kept to one thread: it hands work to its own threads through flags they
  # poll, which TSan cannot see, so it reports a race in dgemm_beta (OpenBLAS's frames
  # only) on its first matrix product. So the stage needs no suppressions.
  (cd /tmp && OPENBLAS_NUM_THREADS=1 LD_PRELOAD="$libtsan" APPLD_LIBRARY="$root/build-tsan" \
    "$root/.venv/bin/python" -m pytest -q -p no:cacheprovider \
    "$root/python/tests/test_tune.py::test_same_seed_same_model_for_one_and_two_workers")
}

total=$SECONDS
part "ASan build" build build-asan address,undefined
part "ASan CTest" asan_ctest
part "ASan pytest" asan_pytest
part "TSan build" build build-tsan thread
part "TSan tests" tsan_tests
timings+=("$(printf '%-14s %4d s' total $((SECONDS - total)))")
printf 'sanitize: %s\n' "${timings[@]}"
