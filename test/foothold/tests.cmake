# Tests of the foothold stage: nominal footholds (eq. (12) with eqs. (1), (3), (4)), the batch search.
perceptive_add_test(foothold/nominal_foothold_test.cpp)
perceptive_add_test(foothold/foothold_optimizer_test.cpp)
