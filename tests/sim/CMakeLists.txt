act_add_test(NAME test_sim_core SOURCES test_sim_core.cpp)
if(TARGET act::perception)
  act_add_test(NAME test_footage_renderer SOURCES test_footage_renderer.cpp LIBS act::perception)
endif()
