#!/usr/bin/env bash
# One entry point for the README's commands. Each installs what is missing (setup.sh), builds, then runs.
#   ./run.sh main   build and run the main job (see README: what it runs today)
#   ./run.sh test   Release build with -Wall -Wextra -Werror, then the whole ctest suite
#   ./run.sh asan   Debug build with -fsanitize=address,undefined, then the ctest suite except the package
#                   tests and the closed-loop scene trials (label closed_loop: minutes each under ASan)
#   ./run.sh bench  Release build, then every Google Benchmark executable in bench/
#   ./run.sh tsan   ThreadSanitizer build of the multi-threaded tests (planner thread, real-time controller
#                   node, map hand-off, mapper thread, lock-free buffers), then runs them
#   ./run.sh fuzz [SECONDS]  clang libFuzzer build (ASan+UBSan) of test/fuzz: replays the committed corpus,
#                   then fuzzes each target for SECONDS (default 30) from it; a crash fails the run
#   ./run.sh fuzz-merge      merges what the last `fuzz` run found into test/fuzz/corpus (then commit it)
#   ./run.sh fuzz-seeds      rewrites the LCM targets' seed messages in test/fuzz/corpus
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
    # Sim seed 1 (camera noise) unless --seed is given: the seed of the CI trial of the same scene
    # (PaperScenesClosedLoop); seed 0 climbs as well since the seventh round on #13 (docs/results.md).
    scene_given=0
    seed_given=0
    for a in "$@"; do
      case "$a" in
        --scenario|--scenario=*|--scene|--scene=*) scene_given=1 ;;
        --seed|--seed=*) seed_given=1 ;;
      esac
    done
    if [ "$seed_given" -eq 0 ]; then set -- --seed 1 "$@"; fi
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
  tsan)
    # GCC's ThreadSanitizer on the tests that run threads. -O1 as for asan. Every target named here must
    # exist: a renamed test fails the build instead of silently leaving the job.
    TSAN_TARGETS=(test_common_latest_value_test test_planning_zmp_planner_test test_apps_planner_thread_test
                  test_apps_controller_loop_test test_apps_map_handoff_test test_apps_mapper_node_test)
    cmake -S . -B build/tsan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DPERCEPTIVE_BUILD_BENCH=OFF \
      -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
      -DCMAKE_CXX_FLAGS="$WARN -fsanitize=thread -fno-omit-frame-pointer" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" >/dev/null
    cmake --build build/tsan -j "$JOBS" --target "${TSAN_TARGETS[@]}"
    export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/test/tsan.supp"
    for t in "${TSAN_TARGETS[@]}"; do
      exe="$(find build/tsan/test -type f -name "$t" | head -n 1)"
      echo "== $t"
      (cd build/tsan && "../../$exe" --gtest_brief=1 "$@")
    done
    ;;
  fuzz)
    # Debian's clang-14 with libFuzzer (libclang-rt-14-dev; setup.sh installs both). Debug's assertions on.
    secs="${1:-30}"
    cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
      -DPERCEPTIVE_BUILD_FUZZ=ON -DPERCEPTIVE_BUILD_TESTS=OFF -DPERCEPTIVE_BUILD_BENCH=OFF -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
      -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
    cmake --build build/fuzz -j "$JOBS" --target fuzz_all
    ctest --test-dir build/fuzz -L fuzz --output-on-failure
    export LSAN_OPTIONS="suppressions=$PWD/test/fuzz/lsan.supp" UBSAN_OPTIONS="print_stacktrace=1"
    rm -rf build/fuzz/found build/fuzz/crashes && mkdir -p build/fuzz/crashes
    fuzzers=(); for c in test/fuzz/corpus/*/; do fuzzers+=("$(basename "$c")"); done
    # Two at a time on CI's two cores; each from a scratch copy of its corpus (the repository's is only read).
    printf '%s\n' "${fuzzers[@]}" | parallel --will-cite -j "$JOBS" --halt now,fail=1 --line-buffer \
      "mkdir -p build/fuzz/found/{} && build/fuzz/test/fuzz/{} -max_total_time=$secs -timeout=10 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix=build/fuzz/crashes/{}- build/fuzz/found/{} test/fuzz/corpus/{} \
       > build/fuzz/{}.log 2>&1 && echo '{}: ok' || { tail -n 60 build/fuzz/{}.log; echo '{}: FAILED, input in build/fuzz/crashes'; exit 1; }"
    ;;
  fuzz-merge)
    for d in build/fuzz/found/*/; do
      t="$(basename "$d")"
      build/fuzz/test/fuzz/"$t" -merge=1 "test/fuzz/corpus/$t" "$d" 2>&1 | tail -n 1
    done
    ;;
  fuzz-seeds)
    cmake --build build/fuzz --target fuzz_seeds
    build/fuzz/test/fuzz/fuzz_seeds test/fuzz/corpus
    # fuzz_yaml_config: the selector byte of each loader (its switch), then the shipped file.
    yaml_dir=test/fuzz/corpus/fuzz_yaml_config
    i=0
    for f in controller foothold gaits mapping robot scenarios apps; do
      { printf "\\x$(printf %02x "$i")"; cat "config/$f.yaml"; } > "$yaml_dir/seed_$f.yaml"
      i=$((i + 1))
    done
    { printf "\\x07"; cat config/experiments/ci.yaml; } > "$yaml_dir/seed_campaign_ci.yaml"
    cp models/anymal_c/anymal_c.urdf test/fuzz/corpus/fuzz_urdf/seed_anymal_c.urdf
    ;;
  bench)
    configure_release
    for b in build/release/bench/bench_*; do "$b" "$@"; done
    ;;
  *)
    echo "usage: ./run.sh main|test|asan|tsan|fuzz|fuzz-merge|fuzz-seeds|bench [args...]" >&2
    exit 2
    ;;
esac
