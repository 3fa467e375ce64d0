act_add_test(NAME test_skeleton SOURCES test_skeleton.cpp)
act_add_test(NAME test_frames SOURCES test_frames.cpp)
