act_add_test(NAME test_polynomial_predictor SOURCES test_polynomial_predictor.cpp)
act_add_test(NAME test_voter SOURCES test_voter.cpp)
act_add_test(NAME test_refiners SOURCES test_refiners.cpp)
act_add_test(NAME test_stereo_noise SOURCES test_stereo_noise.cpp)
