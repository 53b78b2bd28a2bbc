# Tests of the foothold stage: nominal footholds (eq. (12) with eqs. (1), (3), (4)).
perceptive_add_test(foothold/nominal_foothold_test.cpp)
