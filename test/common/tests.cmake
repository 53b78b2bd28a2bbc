perceptive_add_test(common/legs_test.cpp)
perceptive_add_test(common/latest_value_test.cpp)
