# elevation_mapper: POINT_CLOUD + ROBOT_STATE in, ELEVATION_MAP out (issue #11).
#   elevation_mapper_core  static library: the LCM node and its mapping thread (mapper_node.hpp); the tests
#                          link it (test/apps/mapper_node_test.cpp).
#   elevation_mapper       the executable (main.cpp: command line, receive buffer check, summary).
if(NOT TARGET perceptive_app_common)
  return()  # needs the config, model, map and control stages
endif()
add_library(elevation_mapper_core STATIC mapper_node.cpp)
target_include_directories(elevation_mapper_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(elevation_mapper_core PUBLIC perceptive_app_common)
set_target_properties(elevation_mapper_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(elevation_mapper main.cpp)
target_link_libraries(elevation_mapper PRIVATE elevation_mapper_core)
