perceptive_add_test(common/legs_test.cpp)
