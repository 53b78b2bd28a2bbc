# Google Benchmark executables, built by default. Run them all with ./run.sh bench; figures go to
# docs/results.md with the command and the machine.
#
# perceptive_add_bench(<name> <source> [LIBS ...]) -> executable bench_<name>
find_package(benchmark REQUIRED)

function(perceptive_add_bench name source)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(bench_${name} ${source})
  target_link_libraries(bench_${name} PRIVATE perceptive::perceptive benchmark::benchmark ${ARG_LIBS})
  target_compile_definitions(bench_${name} PRIVATE PERCEPTIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

foreach(stage IN LISTS PERCEPTIVE_STAGES)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${stage}.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${stage}.cmake")
  endif()
endforeach()
