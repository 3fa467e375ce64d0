act_add_test(NAME test_offboard_session SOURCES test_offboard_session.cpp LIBS act::onboard)
act_add_test(NAME test_onboard_local_frame SOURCES test_local_frame.cpp LIBS act::onboard)
act_add_test(NAME test_onboard_command_queue SOURCES test_command_queue.cpp LIBS act::onboard)
