# act_vehicle_sim: a simulated multicopter speaking MAVLink 2 (PX4-like / ArduCopter-like
# autopilot emulator over act::vehicle), for act_onboard's tests and users without hardware.
find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  message(STATUS "act: act_vehicle_sim needs CLI11; skipped")
  return()
endif()
add_executable(act_vehicle_sim main.cpp)
target_link_libraries(act_vehicle_sim PRIVATE act::vehicle act::onboard CLI11::CLI11 act_warnings)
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
  # Option validation: each bad value exits 1 with a message naming the option.
  foreach(case "--latency|nan" "--autopilot|inav" "--event|3:explode" "--start|1" "--battery-start|150"
               "--mavlink|tcp:1.2.3.4:5" "--gimbal|sony" "--offboard-loss-action|panic" "--wind|1,inf"
               "--offboard-loss-timeout|0" "--duration|-1" "--start-airborne|inf")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 opt)
    list(GET parts 1 val)
    string(REPLACE "--" "" name "${opt}")
    add_test(NAME act_vehicle_sim_rejects_${name}
             COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:act_vehicle_sim> -DOPT=${opt} -DVAL=${val}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_reject.cmake)
    set_tests_properties(act_vehicle_sim_rejects_${name} PROPERTIES LABELS app)
  endforeach()
endif()
