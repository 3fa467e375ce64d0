act_add_test(NAME test_sim_core SOURCES test_sim_core.cpp)
if(TARGET act::perception)
  act_add_test(NAME test_footage_renderer SOURCES test_footage_renderer.cpp LIBS act::perception)
endif()
act_add_test(NAME test_sim_continuity SOURCES test_sim_continuity.cpp MOCAP)
act_add_test(NAME test_sim_status SOURCES test_sim_status.cpp)
# Perception in the loop from rendered stereo (act_sim --perception rendered): the synthetic
# walker without data, then CMU clips (the same executable with `cmu`).
if(TARGET act::perception)
  act_add_test(NAME test_rendered_perception SOURCES test_rendered_perception.cpp LIBS act::perception LABELS perception TIMEOUT 600)
  # The CMU flights run the same code for longer (~110 s under ASan): default stage only.
  if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
    add_test(NAME test_rendered_perception_cmu COMMAND test_rendered_perception cmu)
    set_tests_properties(test_rendered_perception_cmu PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
                         ENVIRONMENT "ACT_MOCAP_DIR=${ACT_MOCAP_DIR}" LABELS "perception;mocap")
  endif()
endif()
act_add_test(NAME test_sim_pair SOURCES test_sim_pair.cpp MOCAP)
act_add_test(NAME test_view_ceiling SOURCES test_view_ceiling.cpp)
