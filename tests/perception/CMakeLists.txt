if(NOT TARGET act::perception)  # ACT_WITH_OPENCV=OFF
  return()
endif()
# Perception tests (act::perception: OpenCV). Kept to a few executables: compile time.

# The OpenPose test loads tiny ONNX networks with OpenPose's output layout, written by
# make_tiny_openpose.py with Debian's python3-onnx (a fixture CTest runs first).
include(${PROJECT_SOURCE_DIR}/cmake/actPythonOnnx.cmake)
set(_act_py "${ACT_PYTHON_ONNX}")

act_add_test(NAME test_perception_openpose SOURCES test_perception_openpose.cpp LIBS act::perception)
if(_act_py)
  set(_onnx_dir ${CMAKE_CURRENT_BINARY_DIR}/tiny_onnx)
  add_test(NAME perception_make_tiny_onnx
           COMMAND ${_act_py} ${CMAKE_CURRENT_SOURCE_DIR}/make_tiny_openpose.py ${_onnx_dir})
  set_tests_properties(perception_make_tiny_onnx PROPERTIES FIXTURES_SETUP act_tiny_onnx LABELS perception)
  set_property(GLOBAL PROPERTY ACT_TINY_ONNX_DIR ${_onnx_dir})  # apps/act_perceive runs on it too
  set_tests_properties(test_perception_openpose PROPERTIES FIXTURES_REQUIRED act_tiny_onnx
                       ENVIRONMENT "ACT_TINY_ONNX_DIR=${_onnx_dir}")
endif()

# The pose networks bench_detector times (scripts/make_openpose_networks.py, random weights):
# they load through cv::dnn and give OpenPose's 57 channels at 1/8 of the input; their
# arithmetic (cv::dnn's count) agrees with the script's and the published figures.
find_package(nlohmann_json 3 REQUIRED)
act_add_test(NAME test_perception_networks SOURCES test_perception_networks.cpp
             LIBS act::perception nlohmann_json::nlohmann_json)
if(_act_py)
  set(_nets_dir ${CMAKE_CURRENT_BINARY_DIR}/openpose_networks)
  add_test(NAME perception_make_openpose_networks
           COMMAND ${_act_py} ${PROJECT_SOURCE_DIR}/scripts/make_openpose_networks.py ${_nets_dir} --size 368x368 --size 368x576)
  set_tests_properties(perception_make_openpose_networks PROPERTIES FIXTURES_SETUP act_openpose_networks LABELS perception)
  set_tests_properties(test_perception_networks PROPERTIES FIXTURES_REQUIRED act_openpose_networks
                       ENVIRONMENT "ACT_OPENPOSE_NET_DIR=${_nets_dir}")
endif()

# CMU poses are rendered when ACT_MOCAP_DIR is set; the rest runs without data.
act_add_test(NAME test_perception_stereo SOURCES test_perception_stereo.cpp LIBS act::perception MOCAP TIMEOUT 600)

# Real stereo regression on Middlebury Aloe (skipped when ACT_STEREO_DIR is not set).
act_add_test(NAME test_perception_aloe SOURCES test_perception_aloe.cpp LIBS act::perception STEREO)

# Stereo calibration on OpenCV's real sample (ACT_STEREO_DIR/calib), beside OpenCV's own
# stereo_calib procedure in the same run.
act_add_test(NAME test_perception_calibration SOURCES test_perception_calibration.cpp LIBS act::perception STEREO)
# Stereo sources, recording and replay: scripted cameras, real video files, temp recordings.
act_add_test(NAME test_perception_stereo_source SOURCES test_perception_stereo_source.cpp LIBS act::perception)
act_add_test(NAME test_recorded_keypoints SOURCES test_recorded_keypoints.cpp LIBS act::perception)
# The renderer's sensor noise: independent per frame, restarted by reset() (seconds, no data).
act_add_test(NAME test_renderer_noise SOURCES test_renderer_noise.cpp LIBS act::perception)
