if(TARGET act::optimisation)
  act_add_test(NAME test_view_optimiser SOURCES test_view_optimiser.cpp LIBS act::optimisation)
endif()
