perceptive_add_bench(control control_qp_bench.cpp LIBS perceptive_dep::ipopt)
