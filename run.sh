#!/usr/bin/env bash
# One entry point for the README's commands. Each installs what is missing (setup.sh), builds, then runs.
#   ./run.sh main   build and run the main job (see README: what it runs today)
#   ./run.sh test   Release build with -Wall -Wextra -Werror, then the whole ctest suite
#   ./run.sh asan   Debug build with -fsanitize=address,undefined, then the ctest suite except the package
#                   tests and the closed-loop scene trials (label closed_loop: minutes each under ASan)
#   ./run.sh bench  Release build, then every Google Benchmark executable in bench/
set -euo pipefail
cd "$(dirname "$0")"
mode="${1:-main}"
shift || true

./setup.sh

JOBS="$(nproc)"
WARN="-Wall -Wextra -Werror"

configure_release() {
  cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="$WARN" >/dev/null
  cmake --build build/release -j "$JOBS"
}

case "$mode" in
  main)
    configure_release
    # The main job: the simulated ANYmal trotting across the default scenario (flat) with the perceptive
    # controller on the elevation map of the third process, elevation_mapper (footholds stay nominal until
    # the foothold search lands), lockstep.
    if [ $# -eq 0 ]; then set -- --scenario flat; fi
    exec build/release/apps/run_trial/run_trial "$@"
    ;;
  test)
    configure_release
    ctest --test-dir build/release -j "$JOBS" --output-on-failure "$@"
    ;;
  asan)
    # -fno-sanitize=vptr: UBSan's dynamic-type check fires inside LCM's own header (lcm-cpp-impl.hpp,
    # the C callback trampolines cb_func), which we compile but do not own; every other UBSan check and
    # AddressSanitizer stay on.
    cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DPERCEPTIVE_BUILD_BENCH=OFF \
      -DCMAKE_CXX_FLAGS="$WARN -fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
      -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
    cmake --build build/asan -j "$JOBS"
    ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1" \
      ctest --test-dir build/asan -j "$JOBS" --output-on-failure -LE '^(package|closed_loop)$' "$@"
    ;;
  bench)
    configure_release
    for b in build/release/bench/bench_*; do "$b" "$@"; done
    ;;
  *)
    echo "usage: ./run.sh main|test|asan|bench [args...]" >&2
    exit 2
    ;;
esac
