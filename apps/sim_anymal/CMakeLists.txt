# sim_anymal: MuJoCo 2.2 simulation of ANYmal C speaking LCM (apps/msgs), with a simulated depth camera.
#
#   sim_anymal_core  static library: scene composition (scene.hpp), depth camera (depth_camera.hpp),
#                    fall/goal/stuck monitor (trial_monitor.hpp), simulation core with actuator law and
#                    watchdog (sim_core.hpp), lockstep / real-time LCM runners and summary JSON (sim_runner.hpp).
#                    Tests link it (test/apps/sim_*_test.cpp).
#   sim_anymal       the executable (main.cpp: command line only).
find_package(Threads REQUIRED)

add_library(sim_anymal_core STATIC
  scene.cpp
  depth_camera.cpp
  trial_monitor.cpp
  sim_core.cpp
  sim_runner.cpp)
target_include_directories(sim_anymal_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sim_anymal_core
  PUBLIC perceptive::perceptive perceptive_dep::mujoco perceptive_lcm_msgs perceptive_dep::lcm
         perceptive_app_headers perceptive_app_config Threads::Threads)
target_compile_features(sim_anymal_core PUBLIC cxx_std_17)
set_target_properties(sim_anymal_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(sim_anymal main.cpp)
target_link_libraries(sim_anymal PRIVATE sim_anymal_core)
