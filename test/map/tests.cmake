perceptive_add_test(map/analytic_terrain_test.cpp)
perceptive_add_test(map/grid_map_test.cpp)
perceptive_add_test(map/elevation_mapping_test.cpp)
perceptive_add_test(map/terrain_layers_test.cpp)
