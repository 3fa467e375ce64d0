# act_add_test(NAME <name> SOURCES <files...> [LIBS <targets...>] [MOCAP] [STEREO] [LABELS <labels...>] [TIMEOUT <s>])
#
# Builds one CTest executable with the project's warnings. MOCAP tests get the clip
# directory through the ACT_MOCAP_DIR environment variable and report themselves
# skipped (exit code 77, CTest's SKIP_RETURN_CODE) when it is not configured.
# STEREO tests likewise get ACT_STEREO_DIR (the Middlebury Aloe pair).
function(act_add_test)
  cmake_parse_arguments(T "MOCAP;STEREO" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE act::core act_warnings ${T_LIBS})
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  set(env "")
  if(T_MOCAP)
    list(APPEND env "ACT_MOCAP_DIR=${ACT_MOCAP_DIR}")
    list(APPEND T_LABELS mocap)
  endif()
  if(T_STEREO)
    list(APPEND env "ACT_STEREO_DIR=${ACT_STEREO_DIR}")
    list(APPEND T_LABELS stereo)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "${env}" LABELS "${T_LABELS}")
endfunction()

# act_add_example(<name> <source> [LIBS ...]): an example that CTest builds and runs.
function(act_add_example name)
  cmake_parse_arguments(E "MOCAP" "" "LIBS" ${ARGN})
  add_executable(${name} ${E_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE act::core act_warnings ${E_LIBS})
  if(ACT_BUILD_TESTS)
    add_test(NAME ${name} COMMAND ${name})
    set(env "")
    if(E_MOCAP)
      set(env "ACT_MOCAP_DIR=${ACT_MOCAP_DIR}")
    endif()
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS example ENVIRONMENT "${env}")
  endif()
endfunction()
