# Code shared by perceptive_controller and run_trial (and their tests): JSON, latency statistics, the
# control tick and its LCM node, command-line helpers. Static, linked into the apps only (never into
# libperceptive, which does no I/O). Needs the control stage (StandController) in PERCEPTIVE_STAGES.
if(NOT "control" IN_LIST PERCEPTIVE_STAGES OR NOT "config" IN_LIST PERCEPTIVE_STAGES
   OR NOT "model" IN_LIST PERCEPTIVE_STAGES)
  return()
endif()
find_package(Threads REQUIRED)
add_library(perceptive_app_common STATIC
  app_util.cpp
  control_tick.cpp
  controller_node.cpp
  json.cpp
  latency_stats.cpp
  planner_thread.cpp)
target_include_directories(perceptive_app_common PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(perceptive_app_common PUBLIC perceptive::perceptive perceptive_lcm_msgs perceptive_dep::lcm
  Threads::Threads)
set_target_properties(perceptive_app_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
