# The 400 Hz controller loop (lockstep or real time) between the simulator and a perceptive::Controller.
if(NOT TARGET perceptive_app_common)
  return()  # needs the config, model and control stages
endif()
add_executable(perceptive_controller main.cpp)
target_link_libraries(perceptive_controller PRIVATE perceptive_app_common)
