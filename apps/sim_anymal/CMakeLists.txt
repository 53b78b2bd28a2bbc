# sim_anymal: MuJoCo 2.2 simulation of ANYmal C speaking LCM (apps/msgs), with a simulated depth camera.
#
#   sim_anymal_core  static library: scene composition (scene.hpp), depth camera (depth_camera.hpp),
#                    fall/goal/stuck monitor (trial_monitor.hpp), simulation core with actuator law and
#                    watchdog (sim_core.hpp), lockstep / real-time LCM runners and summary JSON (sim_runner.hpp).
#                    Tests link it (test/apps/sim_*_test.cpp).
#                    The trial recorder (trial_recorder.hpp: time series and terrain profile for plots).
#   sim_anymal_video static library: offscreen video (video_recorder.hpp) with MuJoCo's renderer on
#                    headless EGL and OpenCV's VideoWriter; only the executable links it.
#   sim_anymal       the executable (main.cpp: command line only).
find_package(Threads REQUIRED)

add_library(sim_anymal_core STATIC
  scene.cpp
  depth_camera.cpp
  trial_monitor.cpp
  sim_core.cpp
  sim_runner.cpp
  trial_recorder.cpp)
target_include_directories(sim_anymal_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sim_anymal_core
  PUBLIC perceptive::perceptive perceptive_dep::mujoco perceptive_lcm_msgs perceptive_dep::lcm
         perceptive_app_headers perceptive_app_config Threads::Threads)
target_compile_features(sim_anymal_core PUBLIC cxx_std_17)
set_target_properties(sim_anymal_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# EGL (libegl-dev; the run time needs libegl-mesa0 and libgl1-mesa-dri for the surfaceless platform) and
# OpenCV's videoio (FFmpeg backend) for the video.
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
find_path(PERCEPTIVE_EGL_INCLUDE_DIR NAMES EGL/egl.h DOC "Directory holding EGL/egl.h (libegl-dev)")
find_library(PERCEPTIVE_EGL_LIBRARY NAMES EGL DOC "libEGL (libegl-dev)")
if(NOT PERCEPTIVE_EGL_INCLUDE_DIR OR NOT PERCEPTIVE_EGL_LIBRARY)
  message(FATAL_ERROR "EGL not found: install libegl-dev (./setup.sh does).")
endif()
add_library(sim_anymal_video STATIC video_recorder.cpp)
target_include_directories(sim_anymal_video PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_include_directories(sim_anymal_video PRIVATE "${PERCEPTIVE_EGL_INCLUDE_DIR}")
target_link_libraries(sim_anymal_video PUBLIC sim_anymal_core
  PRIVATE "${PERCEPTIVE_EGL_LIBRARY}" opencv_core opencv_imgproc opencv_videoio)
set_target_properties(sim_anymal_video PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(sim_anymal main.cpp)
target_link_libraries(sim_anymal PRIVATE sim_anymal_core sim_anymal_video)
