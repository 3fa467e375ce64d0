find_package(CLI11 CONFIG REQUIRED)
if(NOT TARGET act::perception)
  message(STATUS "act: act_perceive needs act::perception (ACT_WITH_OPENCV), skipped")
  return()
endif()
add_executable(act_perceive main.cpp)
target_link_libraries(act_perceive PRIVATE act::core act::perception act_apps_common CLI11::CLI11 act_warnings)
target_include_directories(act_perceive PRIVATE ${PROJECT_SOURCE_DIR}/tests/perception)  # scene.hpp (demo poses)

if(ACT_BUILD_TESTS)
  set(_d ${CMAKE_CURRENT_BINARY_DIR}/demo)
  # The demo: renders a stereo sequence, writes its calibration, runs the pipeline and
  # writes the figures of docs/perception.md.
  add_test(NAME act_perceive_demo COMMAND act_perceive demo --out ${_d} --frames 3)
  set_tests_properties(act_perceive_demo PROPERTIES FIXTURES_SETUP act_perceive_seq LABELS "perception;app"
                       ENVIRONMENT "ACT_MOCAP_DIR=${ACT_MOCAP_DIR}")
  # Without a model it says what is missing, and fails.
  add_test(NAME act_perceive_no_model
           COMMAND act_perceive --left ${_d}/left_%03d.png --right ${_d}/right_%03d.png --calib ${_d}/calibration.yml)
  set_tests_properties(act_perceive_no_model PROPERTIES FIXTURES_REQUIRED act_perceive_seq LABELS "perception;app"
                       PASS_REGULAR_EXPRESSION "no OpenPose model given.*--model")
  # With a model (the tiny ONNX net of the perception tests): reads the sequence, writes
  # the CSV and the annotated video.
  get_property(_onnx GLOBAL PROPERTY ACT_TINY_ONNX_DIR)
  if(_onnx)
    add_test(NAME act_perceive_run
             COMMAND act_perceive --left ${_d}/left_%03d.png --right ${_d}/right_%03d.png --calib ${_d}/calibration.yml
                     --model ${_onnx}/tiny_openpose_coco.onnx
                     --csv ${_d}/run.csv --video ${_d}/run.avi)
    set_tests_properties(act_perceive_run PROPERTIES FIXTURES_REQUIRED "act_perceive_seq;act_tiny_onnx"
                         LABELS "perception;app" PASS_REGULAR_EXPRESSION "3 frames")
    # Replay: the demo's sequence recorded (StereoRecorder: PNG pairs, timestamps, pose log,
    # calibration) gives the same skeletons through --recording as the image sequences with
    # the same drone poses by frame: the two CSVs are compared byte for byte.
    add_test(NAME act_perceive_run_posed
             COMMAND act_perceive --left ${_d}/left_%03d.png --right ${_d}/right_%03d.png --calib ${_d}/calibration.yml
                     --poses ${_d}/drone_poses.csv --model ${_onnx}/tiny_openpose_coco.onnx --csv ${_d}/run_posed.csv)
    add_test(NAME act_perceive_recording
             COMMAND act_perceive --recording ${_d}/recording --model ${_onnx}/tiny_openpose_coco.onnx --csv ${_d}/recording.csv)
    foreach(_t act_perceive_run_posed act_perceive_recording)
      set_tests_properties(${_t} PROPERTIES FIXTURES_REQUIRED "act_perceive_seq;act_tiny_onnx" FIXTURES_SETUP ${_t}
                           LABELS "perception;app" PASS_REGULAR_EXPRESSION "3 frames")
    endforeach()
    # Every detected person through the identity tracker (--subjects): the CSV has its header and
    # the summary counts the ids.
    add_test(NAME act_perceive_subjects
             COMMAND act_perceive --left ${_d}/left_%03d.png --right ${_d}/right_%03d.png --calib ${_d}/calibration.yml
                     --model ${_onnx}/tiny_openpose_coco.onnx --subjects ${_d}/subjects.csv)
    set_tests_properties(act_perceive_subjects PROPERTIES FIXTURES_REQUIRED "act_perceive_seq;act_tiny_onnx"
                         LABELS "perception;app" PASS_REGULAR_EXPRESSION "3 frames.*subject ids: ")
    add_test(NAME act_perceive_replay_same
             COMMAND ${CMAKE_COMMAND} -E compare_files ${_d}/run_posed.csv ${_d}/recording.csv)
    set_tests_properties(act_perceive_replay_same PROPERTIES FIXTURES_REQUIRED "act_perceive_run_posed;act_perceive_recording"
                         LABELS "perception;app")
  endif()
  # A corrupt calibration file is an error naming the file and the line, whatever else is
  # missing (no model here): a bad number in a matrix, a mount that is not a rotation.
  set(_c ${CMAKE_CURRENT_BINARY_DIR}/corrupt)
  file(MAKE_DIRECTORY ${_c})
  set(_m "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ ")
  set(_k "K1: ${_m}460., 0., 375.5, 0., 460., 239.5, 0., 0., 1. ]\nD1: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n")
  file(WRITE ${_c}/bad_number.yml "%YAML:1.0\nimage_size: [ 752, 480 ]\nK1: ${_m}460., 0., 375.5, 0., 460., 239.5, 0., 0., one ]\n")
  file(WRITE ${_c}/bad_mount.yml "%YAML:1.0\nimage_size: [ 752, 480 ]\n${_k}")
  file(APPEND ${_c}/bad_mount.yml "K2: ${_m}460., 0., 375.5, 0., 460., 239.5, 0., 0., 1. ]\n")
  file(APPEND ${_c}/bad_mount.yml "D2: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n")
  file(APPEND ${_c}/bad_mount.yml "R: ${_m}1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n")
  file(APPEND ${_c}/bad_mount.yml "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.25, 0., 0. ]\n")
  file(APPEND ${_c}/bad_mount.yml "R_BC: ${_m}1., 0., 0., 0., 1., 0., 0., 0., 3. ]\n")
  file(APPEND ${_c}/bad_mount.yml "t_BC: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ 0., 0., 0. ]\n")
  foreach(_case "bad_number|bad_number.yml:7: expected a number, got 'one'"
                "bad_mount|bad_mount.yml:33: field R_BC is not a rotation")
    string(REPLACE "|" ";" _p "${_case}")
    list(GET _p 0 _n)
    list(GET _p 1 _re)
    add_test(NAME act_perceive_corrupt_${_n}
             COMMAND act_perceive --left ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp --right ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
                     --calib ${_c}/${_n}.yml)
    set_tests_properties(act_perceive_corrupt_${_n} PROPERTIES LABELS "perception;app" PASS_REGULAR_EXPRESSION "${_re}")
  endforeach()
  # act_calibrate's file on OpenCV's sample (T in squares: --t-scale 0.025 makes it metres):
  # act_perceive loads it, takes its camera mount, then stops for want of a model.
  get_property(_cal GLOBAL PROPERTY ACT_CALIBRATE_OUT)
  if(_cal)
    add_test(NAME act_perceive_calibrated
             COMMAND act_perceive --left ${ACT_STEREO_DIR}/calib/left01.jpg --right ${ACT_STEREO_DIR}/calib/right01.jpg
                     --calib ${_cal}/calib.yml --t-scale 0.025)
    set_tests_properties(act_perceive_calibrated PROPERTIES FIXTURES_REQUIRED act_calibrate_out LABELS "perception;app;stereo"
                         PASS_REGULAR_EXPRESSION "camera mount from .*calib.yml.*no OpenPose model given")
    add_test(NAME act_perceive_calibrated_conflict
             COMMAND act_perceive --left ${ACT_STEREO_DIR}/calib/left01.jpg --right ${ACT_STEREO_DIR}/calib/right01.jpg
                     --calib ${_cal}/calib.yml --t-scale 0.025 --mount-pitch-deg 5)
    set_tests_properties(act_perceive_calibrated_conflict PROPERTIES FIXTURES_REQUIRED act_calibrate_out
                         LABELS "perception;app;stereo" PASS_REGULAR_EXPRESSION "--mount-pitch-deg: .*gives the camera mount")
  endif()
  # A broken recording is a clear error naming the file and line.
  add_test(NAME act_perceive_recording_broken
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:act_perceive> -DSRC=${_d}/recording -DWORK=${CMAKE_CURRENT_BINARY_DIR}/broken
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/broken_recording.cmake)
  set_tests_properties(act_perceive_recording_broken PROPERTIES FIXTURES_REQUIRED act_perceive_seq LABELS "perception;app")
endif()
