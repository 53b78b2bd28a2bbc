cmake_minimum_required(VERSION 3.25)
project(perceptive VERSION 0.1.0
  DESCRIPTION "Perceptive legged locomotion after Jenelten et al., RA-L 2020"
  LANGUAGES CXX)

# Options. Warnings-as-errors and sanitizers are set by the caller on the configure line (see run.sh);
# nothing here is forced on consumers of the installed package.
option(BUILD_SHARED_LIBS "Build libperceptive as a shared library" ON)
option(PERCEPTIVE_BUILD_APPS "Build the simulator and controller apps (need MuJoCo and LCM)" ON)
option(PERCEPTIVE_BUILD_TESTS "Build the unit tests" ON)
option(PERCEPTIVE_BUILD_BENCH "Build the Google Benchmark executables" ON)
option(PERCEPTIVE_BUILD_FUZZ "Build the libFuzzer targets of test/fuzz (clang only; ./run.sh fuzz)" OFF)

# Pipeline stages, in layering order: each stage may include only itself and the stages before it in this
# list (checked by the ctest layering.include_order, test/common/include_layering_test.sh, which reads the
# order from here). Each is a folder of src/, include/, test/ and a bench/<stage>.cmake, and one library
# component perceptive::<stage> (src/CMakeLists.txt). A developer may configure a subset, e.g.
# -DPERCEPTIVE_STAGES="common;model", to build and test one stage alone (it must hold the stages its
# stages use, see cmake/PerceptiveComponents.cmake); releases and CI build all.
set(PERCEPTIVE_ALL_STAGES common config model map foothold gait planning control)
set(PERCEPTIVE_STAGES "${PERCEPTIVE_ALL_STAGES}" CACHE STRING "Stages to build (developer subset)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(PerceptiveDependencies)
include(PerceptiveComponents)

# Check the subset, then look up only the dependencies of the stages being built.
foreach(stage IN LISTS PERCEPTIVE_STAGES)
  if(NOT stage IN_LIST PERCEPTIVE_ALL_STAGES)
    message(FATAL_ERROR "PERCEPTIVE_STAGES: unknown stage '${stage}' (stages: ${PERCEPTIVE_ALL_STAGES})")
  endif()
  list(FIND PERCEPTIVE_ALL_STAGES ${stage} stage_rank)
  foreach(used IN LISTS PERCEPTIVE_STAGE_USES_${stage})
    list(FIND PERCEPTIVE_ALL_STAGES ${used} used_rank)
    if(used_rank LESS 0 OR NOT used_rank LESS stage_rank)
      message(FATAL_ERROR "cmake/PerceptiveComponents.cmake: stage '${stage}' uses '${used}', which is not "
                          "beneath it in PERCEPTIVE_ALL_STAGES (${PERCEPTIVE_ALL_STAGES})")
    endif()
    if(NOT used IN_LIST PERCEPTIVE_STAGES)
      message(FATAL_ERROR "PERCEPTIVE_STAGES='${PERCEPTIVE_STAGES}': stage '${stage}' uses '${used}'; "
                          "add it to the subset")
    endif()
  endforeach()
endforeach()
perceptive_stage_dependencies(perceptive_library_deps ${PERCEPTIVE_STAGES})
foreach(dep IN LISTS perceptive_library_deps)
  perceptive_find_dependency(${dep})
endforeach()

add_subdirectory(src)

if(PERCEPTIVE_BUILD_APPS OR PERCEPTIVE_BUILD_TESTS)
  include(AppDependencies)
  add_subdirectory(apps)  # also holds the LCM message types the tests use
endif()

if(PERCEPTIVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

if(PERCEPTIVE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(PERCEPTIVE_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(test/fuzz)
endif()

include(PerceptiveInstall)
