# act::onboard: the offboard session and its pieces (no sockets), then the transports (UDP, a pty).
act_add_test(NAME test_offboard_session SOURCES test_offboard_session.cpp LIBS act::onboard)
act_add_test(NAME test_onboard_local_frame SOURCES test_local_frame.cpp LIBS act::onboard)
act_add_test(NAME test_onboard_command_queue SOURCES test_command_queue.cpp LIBS act::onboard)
act_add_test(NAME test_link SOURCES test_link.cpp LIBS act::onboard util)
act_add_test(NAME test_mavlink_connection SOURCES test_mavlink_connection.cpp LIBS act::onboard util)
