# act_sim: the MoCap flight simulator (ACT vs the Active Track baseline on CMU clips).
find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND OR NOT TARGET act::perception)
  message(STATUS "act: act_sim needs CLI11 and OpenCV (act::perception); skipped")
  return()
endif()
add_executable(act_sim main.cpp)
target_link_libraries(act_sim PRIVATE act::core act::perception act_apps_common CLI11::CLI11 act_warnings)
install(TARGETS act_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The gnuplot scripts are committed here and compiled into the app, which writes them
# next to its data and runs gnuplot on them (so an installed act_sim needs no repo files).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/fig11.gp ACT_FIG11_GP)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/fig12.gp ACT_FIG12_GP)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/plot_scripts.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/plot_scripts.hpp @ONLY)
target_include_directories(act_sim PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS fig11.gp fig12.gp)

# The README's first command: no data, no option but --out (the synthetic walker and dancer).
if(ACT_BUILD_TESTS)
  add_test(NAME act_sim_first_run
    COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:act_sim> "-DARGS=" -DCLIPS=walker,dancer -DSET=synthetic -DENV_CLEAR=1
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/first_run -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.cmake)
  set_tests_properties(act_sim_first_run PROPERTIES LABELS app TIMEOUT 300)
endif()
# One system: no plots (they compare two), and the last line does not claim any.
if(ACT_BUILD_TESTS)
  add_test(NAME act_sim_one_system COMMAND act_sim --systems act --duration 2 --out ${CMAKE_CURRENT_BINARY_DIR}/one_system)
  set_tests_properties(act_sim_one_system PROPERTIES LABELS app ENVIRONMENT "ACT_MOCAP_DIR="
    PASS_REGULAR_EXPRESSION "Wrote [^\n]*act_frames.csv[^\n]*\n\\(no plots: they compare both systems"
    FAIL_REGULAR_EXPRESSION "Wrote [^\n]*(png|activetrack)")
endif()
# The ceiling (--ceiling): printed per set and written, on the synthetic subject without data.
if(ACT_BUILD_TESTS)
  add_test(NAME act_sim_ceiling COMMAND act_sim --systems act --duration 4 --ceiling --out ${CMAKE_CURRENT_BINARY_DIR}/bound_run)
  set_tests_properties(act_sim_ceiling PROPERTIES LABELS app ENVIRONMENT "ACT_MOCAP_DIR="
    PASS_REGULAR_EXPRESSION "ceiling at --vmax: estimate +[0-9.]+%, bound +[0-9.]+%; ideal follower of the current view +[0-9.]+%.*Wrote [^\n]*ceiling[.]csv")
endif()
# The README's CMU run, shortened: one CMU clip, both systems, plots and video.
if(ACT_BUILD_TESTS AND ACT_MOCAP_DIR)
  add_test(NAME act_sim_smoke
    COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:act_sim> "-DARGS=--clip|${ACT_MOCAP_DIR}/02_01.amc|--duration|2|--video"
            -DCLIPS=02_01 -DSET=clip -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.cmake)
  set_tests_properties(act_sim_smoke PROPERTIES LABELS "mocap;app" TIMEOUT 300)
endif()
# The held-out set: the four shared clips in neither set (a BVH, an AMC, two C3D files of markers).
if(ACT_BUILD_TESTS AND ACT_MOCAP_DIR)
  add_test(NAME act_sim_heldout COMMAND act_sim --set heldout --systems act --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/heldout)
  set_tests_properties(act_sim_heldout PROPERTIES LABELS "mocap;app" TIMEOUT 300 ENVIRONMENT "ACT_MOCAP_DIR=${ACT_MOCAP_DIR}"
    PASS_REGULAR_EXPRESSION "\n131_01 +act +207 [^\n]*\nbackflip +act +52 [^\n]*\n135_02 +act +1084 [^\n]*\n85_02 +act +169 ")
endif()
# Rendered perception (the stereo pair rendered and run through the pipeline): deterministic,
# on the synthetic walker without data; and with a network given (--model: the tiny ONNX net
# of the perception tests, OpenPose's output layout) the OpenPose decoder replaces the
# stand-in detector and the loop runs on (it "detects" nonsense: the plumbing is what is tested).
# Its two 3 s runs are the determinism check (~100 s under ASan, where test_rendered_perception
# already runs the same code): default stage only.
if(ACT_BUILD_TESTS AND ACT_MOCAP_DIR)
  # Issue 14: the salsa couple, every system, the pair's table and columns.
  add_test(NAME act_sim_partner COMMAND act_sim --clip ${ACT_MOCAP_DIR}/60_01.amc --partner ${ACT_MOCAP_DIR}/61_01.amc
           --duration 3 --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/partner)
  set_tests_properties(act_sim_partner PROPERTIES LABELS "mocap;app" TIMEOUT 300
    PASS_REGULAR_EXPRESSION "The pair \\(60_01 with partner [^\n]*61_01[^\n]*\n[^\n]*both%[^\n]*\n60_01 +act +[^\n]*\n60_01 +act-target[^\n]*\n60_01 +act-group[^\n]*\n60_01 +activetrack")
  # With the stereo noise act-target and act-group tell the two apart through the SubjectTracker
  # (unlabelled, shuffled per frame): the identity table, no switch, the filmed person the lead.
  add_test(NAME act_sim_partner_tracked COMMAND act_sim --clip ${ACT_MOCAP_DIR}/60_01.amc --partner ${ACT_MOCAP_DIR}/61_01.amc
           --perception stereo --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/partner_tracked)
  set_tests_properties(act_sim_partner_tracked PROPERTIES LABELS "mocap;app" TIMEOUT 300
    PASS_REGULAR_EXPRESSION "Identity \\(SubjectTracker[^\n]*\n60_01 +act-target +identity_switches 0  target_is_subject yes\n60_01 +act-group +identity_switches 0  target_is_subject yes")
endif()
if(ACT_BUILD_TESTS)
  if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
    add_test(NAME act_sim_rendered
      COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:act_sim> "-DARGS=--clip|synthetic:walker|--duration|3" -DCLIP=walker
              -DOUT=${CMAKE_CURRENT_BINARY_DIR}/rendered -P ${CMAKE_CURRENT_SOURCE_DIR}/rendered_test.cmake)
    set_tests_properties(act_sim_rendered PROPERTIES LABELS "app;perception" TIMEOUT 300 ENVIRONMENT "ACT_MOCAP_DIR=")
  endif()
  get_property(_onnx GLOBAL PROPERTY ACT_TINY_ONNX_DIR)
  if(_onnx)
    add_test(NAME act_sim_rendered_openpose
             COMMAND act_sim --clip synthetic:walker --duration 1 --perception rendered --model ${_onnx}/tiny_openpose_coco.onnx
                     --systems act --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/rendered_openpose)
    set_tests_properties(act_sim_rendered_openpose PROPERTIES FIXTURES_REQUIRED act_tiny_onnx LABELS "app;perception"
                         ENVIRONMENT "ACT_MOCAP_DIR=" PASS_REGULAR_EXPRESSION "Rendered perception: 3D error")
  endif()
endif()
