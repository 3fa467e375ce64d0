act_add_test(NAME test_vehicle_multicopter SOURCES test_multicopter.cpp)
act_add_test(NAME test_vehicle_autopilot_px4 SOURCES test_autopilot_px4.cpp LIBS act::mavlink)
