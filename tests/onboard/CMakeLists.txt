# act::onboard: the offboard session and its pieces (no sockets), then the transports (UDP, a pty).
act_add_test(NAME test_offboard_session SOURCES test_offboard_session.cpp LIBS act::onboard)
act_add_test(NAME test_onboard_local_frame SOURCES test_local_frame.cpp LIBS act::onboard)
act_add_test(NAME test_onboard_command_queue SOURCES test_command_queue.cpp LIBS act::onboard)
act_add_test(NAME test_clock_sync SOURCES test_clock_sync.cpp LIBS act::onboard)
act_add_test(NAME test_pose_history SOURCES test_pose_history.cpp LIBS act::onboard)
act_add_test(NAME test_link SOURCES test_link.cpp LIBS act::onboard util)
act_add_test(NAME test_mavlink_connection SOURCES test_mavlink_connection.cpp LIBS act::onboard util)

# act_onboard in closed loop on loopback, in real time, judged from the vehicle's truth log.
# The apps are defined after tests/, so this runs at the end of the top-level directory.
function(act_onboard_closed_loop_tests)
  if(NOT (TARGET act_onboard AND TARGET act_vehicle_sim AND TARGET act_sim AND TARGET act_perceive AND ACT_MOCAP_DIR))
    message(STATUS "act: the closed-loop onboard tests need act_onboard, act_vehicle_sim, act_sim and ACT_MOCAP_DIR; skipped")
    return()
  endif()
  find_package(nlohmann_json 3 REQUIRED)
  find_program(ACT_NODE NAMES node nodejs REQUIRED)
  set(dir ${PROJECT_SOURCE_DIR}/tests/onboard)
  add_executable(test_onboard_closed_loop ${dir}/test_onboard_closed_loop.cpp)
  target_link_libraries(test_onboard_closed_loop PRIVATE act::core act_warnings nlohmann_json::nlohmann_json)
  target_include_directories(test_onboard_closed_loop PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(test_onboard_closed_loop PRIVATE
    ACT_ONBOARD_BIN="$<TARGET_FILE:act_onboard>" ACT_VEHICLE_SIM_BIN="$<TARGET_FILE:act_vehicle_sim>"
    ACT_SIM_BIN="$<TARGET_FILE:act_sim>" ACT_PERCEIVE_BIN="$<TARGET_FILE:act_perceive>" ACT_NODE_BIN="${ACT_NODE}"
    ACT_NODE_AUTOPILOT="${dir}/node/autopilot.js"
    ACT_TEST_WORK_DIR="${PROJECT_BINARY_DIR}/tests/onboard/closed_loop")
  add_dependencies(test_onboard_closed_loop act_onboard act_vehicle_sim act_sim act_perceive)
  set(scenarios flight:135_06 flight:35_17 sigkill subject_dropout pilot_takeover pilot_takeover_ardupilot link_cut geofence low_battery sigint planner_stall node_autopilot
      cameras_sim cameras_stall flight_pair)
  # Under the sanitizers the four scenarios that drive every thread of act_onboard through a
  # failsafe (the camera loop losing the subject, the link dropping, the planner stalling, the
  # perception thread's cameras running dry): the others fly the same code for longer in real
  # time, and CI's time is bounded (.ci/run).
  if(CMAKE_CXX_FLAGS MATCHES "sanitize")
    set(scenarios subject_dropout link_cut planner_stall cameras_stall)
  endif()
  foreach(sc IN LISTS scenarios)
    string(REPLACE ":" "_" name "${sc}")
    string(REPLACE ":" ";" args "${sc}")
    add_test(NAME onboard_${name} COMMAND test_onboard_closed_loop ${args})
    set_tests_properties(onboard_${name} PROPERTIES ENVIRONMENT "ACT_MOCAP_DIR=${ACT_MOCAP_DIR}"
                         LABELS "mocap;onboard;realtime" TIMEOUT 180 SKIP_RETURN_CODE 77)
    # The flights and the pilot takeovers assert 100 ms timings: they run alone. On a saturated
    # 2-core VM the host's CPU quota stalls a whole vCPU for ~100 ms (docs/onboard.md, "Measured").
    # The cameras' scenarios render and run SGBM on both cores: alone too.
    if(name MATCHES "^(flight_|pilot_takeover|cameras_)")
      set_tests_properties(onboard_${name} PROPERTIES RUN_SERIAL TRUE)
    endif()
  endforeach()
  # The cameras' errors, before anything connects (exit 1, the message naming file and line):
  # a camera that cannot open, a corrupt calibration file.
  set(_w ${PROJECT_BINARY_DIR}/tests/onboard/cameras)
  file(MAKE_DIRECTORY ${_w})
  set(_m "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ ")
  set(_v "!!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n")
  file(WRITE ${_w}/rig.yml "%YAML:1.0\nimage_size: [ 752, 480 ]\nK1: ${_m}450., 0., 376., 0., 450., 240., 0., 0., 1. ]\nD1: ${_v}"
       "K2: ${_m}450., 0., 376., 0., 450., 240., 0., 0., 1. ]\nD2: ${_v}R: ${_m}1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n"
       "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.12, 0., 0. ]\n")
  file(WRITE ${_w}/corrupt.yml "%YAML:1.0\nimage_size: [ 752, 480 ]\nK1: ${_m}450., 0., 376., 0., 450., 240., 0., 0., one ]\n")
  add_test(NAME onboard_camera_cannot_open
           COMMAND act_onboard --left-camera ${_w}/no_such_left.avi --right-camera ${_w}/no_such_right.avi --calib ${_w}/rig.yml
                   --mavlink udpin:127.0.0.1:14899 --connect-timeout 1)
  set_tests_properties(onboard_camera_cannot_open PROPERTIES LABELS "onboard;app"
                       PASS_REGULAR_EXPRESSION "act_onboard: .*no_such_(left|right).avi: no such video file")
  add_test(NAME onboard_camera_corrupt_calib
           COMMAND act_onboard --left-camera ${_w}/no_such_left.avi --right-camera ${_w}/no_such_right.avi --calib ${_w}/corrupt.yml
                   --mavlink udpin:127.0.0.1:14899 --connect-timeout 1)
  set_tests_properties(onboard_camera_corrupt_calib PROPERTIES LABELS "onboard;app"
                       PASS_REGULAR_EXPRESSION "act_onboard: .*corrupt.yml:7: expected a number, got 'one'")
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL act_onboard_closed_loop_tests)
