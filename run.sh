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
    # The main job (issue #13): the simulated ANYmal's perceptive trot up the paper's steep stairs
    # (12 x 0.17 m), mapping from its own depth camera in the third process (elevation_mapper), the batch
    # foothold search on that map, lockstep; prints the trial report. Options are run_trial's; the scene
    # is stairs_steep_up unless one of them names another (--scenario or --scene).
    scene_given=0
    for a in "$@"; do case "$a" in --scenario|--scenario=*|--scene|--scene=*) scene_given=1 ;; esac; done
    if [ "$scene_given" -eq 0 ]; then set -- --scenario stairs_steep_up "$@"; fi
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
    # -O1 (ASan's own advice) instead of Debug's -O0: Eigen at -O0 made the sanitizer suite the larger half
    # of CI's hour; Debug's assertions (no NDEBUG, Eigen's range checks) stay on.
    cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DPERCEPTIVE_BUILD_BENCH=OFF \
      -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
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
