# Needs the planning component (branch planning) until it is merged.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/include/act/planning/replanner.hpp)
  message(STATUS "act: tests/cinematographer need include/act/planning; skipped")
  return()
endif()
act_add_test(NAME test_cinematographer SOURCES test_cinematographer.cpp)
act_add_test(NAME test_cinematographer_loop SOURCES test_cinematographer_loop.cpp MOCAP)
