act_add_test(NAME test_mocap_clips SOURCES test_mocap_clips.cpp MOCAP)
act_add_test(NAME test_mocap_resample SOURCES test_mocap_resample.cpp)
