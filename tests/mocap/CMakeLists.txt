act_add_test(NAME test_mocap_clips SOURCES test_mocap_clips.cpp MOCAP)
act_add_test(NAME test_mocap_resample SOURCES test_mocap_resample.cpp)
act_add_test(NAME test_mocap_cross_format SOURCES test_mocap_cross_format.cpp MOCAP)
act_add_test(NAME test_mocap_errors SOURCES test_mocap_errors.cpp MOCAP)
