perceptive_add_bench(control control_qp_bench.cpp LIBS perceptive_dep::ipopt)
perceptive_add_bench(control_wbc control_wbc_bench.cpp)
