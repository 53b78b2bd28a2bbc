# Code shared by the apps (and their tests), linked into the apps only (never into libperceptive, which
# does no I/O):
#   perceptive_app_headers  header-only, every app: JSON files on nlohmann-json (json_file.hpp) and
#                           CLI11 helpers (cli.hpp).
#   perceptive_app_config   static, every app: config/apps.yaml (app_config.hpp; the library's YAML reader)
#                           and the wire bounds of variable-length messages (lcm_bounds.hpp).
#   perceptive_app_common   static, perceptive_controller, elevation_mapper and run_trial: latency
#                           statistics, the control tick and its LCM node, the map hand-off, paths. Needs
#                           the control and map stages in PERCEPTIVE_STAGES.
add_library(perceptive_app_headers INTERFACE)
target_include_directories(perceptive_app_headers INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(perceptive_app_headers INTERFACE perceptive_dep::json perceptive_dep::cli11)
target_compile_features(perceptive_app_headers INTERFACE cxx_std_17)

if(NOT "config" IN_LIST PERCEPTIVE_STAGES)
  return()
endif()
add_library(perceptive_app_config STATIC app_config.cpp)
target_include_directories(perceptive_app_config PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(perceptive_app_config PUBLIC perceptive::perceptive)
target_compile_features(perceptive_app_config PUBLIC cxx_std_17)
set_target_properties(perceptive_app_config PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(NOT "control" IN_LIST PERCEPTIVE_STAGES OR NOT "map" IN_LIST PERCEPTIVE_STAGES OR NOT "config" IN_LIST PERCEPTIVE_STAGES
   OR NOT "model" IN_LIST PERCEPTIVE_STAGES)
  return()
endif()
find_package(Threads REQUIRED)
add_library(perceptive_app_common STATIC
  app_util.cpp
  control_tick.cpp
  controller_node.cpp
  footholds_publisher.cpp
  latency_stats.cpp
  map_handoff.cpp
  planner_thread.cpp)
target_include_directories(perceptive_app_common PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(perceptive_app_common PUBLIC perceptive::perceptive perceptive_lcm_msgs perceptive_dep::lcm
  perceptive_app_headers perceptive_app_config Threads::Threads)
set_target_properties(perceptive_app_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
