if(TARGET act::optimisation)
  act_add_test(NAME test_sphere_detour SOURCES test_sphere_detour.cpp LIBS act::optimisation)
  target_include_directories(test_sphere_detour PRIVATE ${PROJECT_SOURCE_DIR}/tests/planning)
endif()
