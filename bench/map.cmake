perceptive_add_bench(map map_elevation_bench.cpp)
# One update with a cloud from the simulated camera on the staircase (needs apps/map_render).
if(TARGET map_render_core)
  perceptive_add_bench(map_sim map_sim_camera_bench.cpp LIBS map_render_core)
endif()
