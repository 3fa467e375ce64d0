# act_vehicle_sim: a simulated multicopter speaking MAVLink 2 (PX4-like / ArduCopter-like
# autopilot emulator over act::vehicle), for act_onboard's tests and users without hardware.
find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  message(STATUS "act: act_vehicle_sim needs CLI11; skipped")
  return()
endif()
add_executable(act_vehicle_sim main.cpp)
target_link_libraries(act_vehicle_sim PRIVATE act::vehicle act::onboard act_apps_common CLI11::CLI11 act_warnings)
install(TARGETS act_vehicle_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(ACT_BUILD_TESTS)
  # Smoke test: a tiny MAVLink client (the codec and transports) starts the app, hears its
  # HEARTBEAT, asks for LOCAL_POSITION_NED at 50 Hz, measures the rate from receive times,
  # sends set-points, and checks the truth log and the summary.
  add_executable(act_vehicle_sim_smoke smoke_client.cpp)
  target_link_libraries(act_vehicle_sim_smoke PRIVATE act::onboard act_warnings)
  add_test(NAME act_vehicle_sim_smoke
           COMMAND act_vehicle_sim_smoke $<TARGET_FILE:act_vehicle_sim> ${CMAKE_CURRENT_BINARY_DIR}/smoke)
  set_tests_properties(act_vehicle_sim_smoke PROPERTIES LABELS app TIMEOUT 60)
  # Offboard over UDP with latency and a link cut: the 1 s rule, loss -> AUTO.LOITER, no return.
  add_executable(act_vehicle_sim_offboard offboard_client.cpp)
  target_link_libraries(act_vehicle_sim_offboard PRIVATE act::onboard act_warnings)
  add_test(NAME act_vehicle_sim_offboard
           COMMAND act_vehicle_sim_offboard $<TARGET_FILE:act_vehicle_sim> ${CMAKE_CURRENT_BINARY_DIR}/offboard)
  set_tests_properties(act_vehicle_sim_offboard PROPERTIES LABELS app TIMEOUT 60)
  # Every option with a bad value: tests/apps/bad_options.cmake (apps_reject_bad_options).
endif()
