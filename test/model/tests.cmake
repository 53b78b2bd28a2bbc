perceptive_add_test(model/model_files_test.cpp MUJOCO LIBS perceptive_dep::urdfdom)
perceptive_add_test(model/leg_kinematics_test.cpp)
perceptive_add_test(model/robot_model_test.cpp)
perceptive_add_test(model/robot_model_mujoco_test.cpp MUJOCO LIBS perceptive_dep::urdfdom)
