# act::onboard transport tests: the byte link (UDP, serial through a pty) and the MAVLink connection.
act_add_test(NAME test_link SOURCES test_link.cpp LIBS act::onboard util)
act_add_test(NAME test_mavlink_connection SOURCES test_mavlink_connection.cpp LIBS act::onboard util)
