perceptive_add_test(control/qp_solver_test.cpp IPOPT)
perceptive_add_test(control/stand_controller_test.cpp MUJOCO)
