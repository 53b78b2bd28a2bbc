# Tests of the apps: LCM message types and channels (apps/msgs). memq:// only, never the network.
perceptive_add_test(apps/lcm_messages_test.cpp LCM)
