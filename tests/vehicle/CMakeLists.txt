act_add_test(NAME test_vehicle_multicopter SOURCES test_multicopter.cpp LIBS act::vehicle)
act_add_test(NAME test_vehicle_autopilot_px4 SOURCES test_autopilot_px4.cpp LIBS act::vehicle)
act_add_test(NAME test_vehicle_autopilot_ardupilot SOURCES test_autopilot_ardupilot.cpp LIBS act::vehicle)
act_add_test(NAME test_vehicle_gimbal_battery SOURCES test_gimbal_battery.cpp LIBS act::vehicle)
