# libFuzzer targets (issue #15), built only with -DPERCEPTIVE_BUILD_FUZZ=ON and clang (./run.sh fuzz: Debian's
# clang-14 and libclang-rt-14-dev, with ASan and UBSan). Every target is also registered with ctest in that
# build: it replays its committed corpus (test/fuzz/corpus/<target>/) once, so a fixed crash stays fixed.
#   fuzz_lcm_decode    every LCM type decoded from bytes as the receivers do (bound check first), round trip
#   fuzz_map_handoff   the controller's MapHandoff: receive, handOver, acquire, Terrain queries
#   fuzz_mapper_node   elevation_mapper's node: raw clouds and states, mapping, layers, publish (memq://)
#   fuzz_point_cloud   ElevationMapping::update + TerrainLayers::compute on raw poses, body points, points
#   fuzz_yaml_config   every YAML loader (config/ and the apps' files) on arbitrary text
#   fuzz_urdf          RobotModel::fromUrdfString on arbitrary text
# fuzz_seeds (not a fuzzer) writes the LCM targets' seed messages.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PERCEPTIVE_BUILD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()
if(NOT TARGET perceptive_app_common OR NOT TARGET elevation_mapper_core OR NOT TARGET run_experiments_core)
  message(FATAL_ERROR "PERCEPTIVE_BUILD_FUZZ needs the apps (PERCEPTIVE_BUILD_APPS=ON)")
endif()

set(PERCEPTIVE_FUZZ_CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/corpus")
add_custom_target(fuzz_all)

function(perceptive_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_definitions(${name} PRIVATE PERCEPTIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_all ${name})
  # Replays the committed corpus (every file once, no mutation): a regression test in the fuzz build.
  add_test(NAME ${name}.corpus COMMAND ${name} -runs=0 "${PERCEPTIVE_FUZZ_CORPUS}/${name}")
  set_tests_properties(${name}.corpus PROPERTIES LABELS fuzz
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;UBSAN_OPTIONS=print_stacktrace=1")
endfunction()

perceptive_add_fuzzer(fuzz_lcm_decode perceptive_app_config perceptive_lcm_msgs)
perceptive_add_fuzzer(fuzz_map_handoff perceptive_app_common)
perceptive_add_fuzzer(fuzz_mapper_node elevation_mapper_core)
perceptive_add_fuzzer(fuzz_point_cloud perceptive::perceptive)
perceptive_add_fuzzer(fuzz_yaml_config run_experiments_core)
perceptive_add_fuzzer(fuzz_urdf perceptive::perceptive)

add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE perceptive_app_common)
add_dependencies(fuzz_all fuzz_seeds)
