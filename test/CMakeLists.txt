# Unit and integration tests. test/ mirrors src/: test/<stage>/<name>_test.cpp tests src/<stage>/<name>.cpp.
#
# perceptive_add_test(<path relative to test/> [MUJOCO] [LCM] [IPOPT] [LABEL l] [LIBS ...])
# builds one gtest executable per file, linked with libperceptive, gtest_main and the counting allocator
# (test/support/alloc_counter.hpp), and registers every TEST with ctest.
#   MUJOCO  link MuJoCo (reference dynamics, simulator tests)
#   LCM     link LCM and the generated message headers
#   IPOPT   link Ipopt directly (reference solver in tests)
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(perceptive_test_alloc OBJECT support/alloc_counter.cpp)
target_include_directories(perceptive_test_alloc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

function(perceptive_add_test path)
  cmake_parse_arguments(ARG "MUJOCO;LCM;IPOPT" "LABEL" "LIBS" ${ARGN})
  get_filename_component(name "${path}" NAME_WE)
  get_filename_component(dir "${path}" DIRECTORY)
  set(target "test_${dir}_${name}")
  string(REPLACE "/" "_" target "${target}")
  add_executable(${target} ${path} $<TARGET_OBJECTS:perceptive_test_alloc>)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${target} PRIVATE perceptive::perceptive GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_compile_definitions(${target} PRIVATE
    PERCEPTIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PERCEPTIVE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(ARG_MUJOCO)
    target_link_libraries(${target} PRIVATE perceptive_dep::mujoco)
  endif()
  if(ARG_LCM)
    target_link_libraries(${target} PRIVATE perceptive_dep::lcm perceptive_lcm_msgs)
  endif()
  if(ARG_IPOPT)
    target_link_libraries(${target} PRIVATE perceptive_dep::ipopt)
  endif()
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${ARG_LABEL})
endfunction()

# Each stage lists its tests in test/<stage>/tests.cmake (kept per stage so stages evolve independently);
# test/apps and test/package hold the tests of the apps and of the installed package.
foreach(dir IN LISTS PERCEPTIVE_STAGES ITEMS apps package)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/tests.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${dir}/tests.cmake")
  endif()
endforeach()
