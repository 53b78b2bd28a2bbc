# map_render: pictures of the elevation map built in-process from the simulator's camera (no LCM).
#   map_render_core  static library: in-process camera → ElevationMapping → TerrainLayers and the
#                    ground truth of a scene (sim_mapping.hpp), PNG rendering of layers (render.hpp).
#                    The accuracy tests (test/apps/map_*_test.cpp) and bench/map_sim_camera_bench.cpp link it.
#   map_render       the executable (main.cpp).
# Needs the map stage and what perceptive_app_common needs (apps/common/CMakeLists.txt); sim_anymal_core
# is defined later in the folder order, which target_link_libraries allows.
foreach(stage IN ITEMS map control config model)
  if(NOT "${stage}" IN_LIST PERCEPTIVE_STAGES)
    return()
  endif()
endforeach()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(map_render_core STATIC sim_mapping.cpp render.cpp map_file.cpp)
target_include_directories(map_render_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(map_render_core PUBLIC sim_anymal_core perceptive::perceptive perceptive_app_headers opencv_core opencv_imgproc
                      opencv_imgcodecs)
target_compile_features(map_render_core PUBLIC cxx_std_17)

add_executable(map_render main.cpp)
target_link_libraries(map_render PRIVATE map_render_core perceptive_app_common)
