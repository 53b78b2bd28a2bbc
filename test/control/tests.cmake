perceptive_add_test(control/qp_solver_test.cpp IPOPT)
perceptive_add_test(control/stand_controller_test.cpp MUJOCO)
perceptive_add_test(control/wbc_test.cpp MUJOCO IPOPT)
perceptive_add_test(control/joint_impedance_test.cpp)
