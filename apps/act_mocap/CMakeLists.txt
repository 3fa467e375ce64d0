find_package(CLI11 CONFIG REQUIRED)
add_executable(act_mocap main.cpp)
target_link_libraries(act_mocap PRIVATE act::core act_apps_common CLI11::CLI11 act_warnings)
install(TARGETS act_mocap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} OPTIONAL)

if(ACT_BUILD_TESTS)
  if(ACT_MOCAP_DIR)
    # The summary of a real clip and a 25 Hz CSV export (343 frames at 120 Hz = 2.85 s -> 72 rows).
    add_test(NAME act_mocap_summary COMMAND act_mocap 02_01.amc --csv ${CMAKE_CURRENT_BINARY_DIR}/02_01_25hz.csv --rate 25)
    set_tests_properties(act_mocap_summary PROPERTIES LABELS "mocap;app" ENVIRONMENT "ACT_MOCAP_DIR=${ACT_MOCAP_DIR}"
      PASS_REGULAR_EXPRESSION "frames +343\n.*stature +1\\.[4-9][0-9]* m.*never valid +none\n.*\\(72 rows at 25 Hz")
    # A C3D file of CMU's markers, mapped to the 13 joints (act/mocap/c3d_markers.hpp).
    add_test(NAME act_mocap_c3d COMMAND act_mocap 85_02)
    set_tests_properties(act_mocap_c3d PROPERTIES LABELS "mocap;app" ENVIRONMENT "ACT_MOCAP_DIR=${ACT_MOCAP_DIR}"
      PASS_REGULAR_EXPRESSION "85_02[.]c3d\nformat +C3D\nframes +810\n.*stature +1\.[4-9][0-9]* m.*never valid +none")
  endif()
  # A missing clip is an error naming the file, not a crash.
  add_test(NAME act_mocap_missing_clip COMMAND act_mocap ${CMAKE_CURRENT_BINARY_DIR}/no_such_clip.bvh)
  set_tests_properties(act_mocap_missing_clip PROPERTIES LABELS app ENVIRONMENT "ACT_MOCAP_DIR="
    PASS_REGULAR_EXPRESSION "--clip: clip '[^\n]*no_such_clip.bvh' is not a file")
  # Without a clip: the built-in synthetic walker (no data needed), resampled to 25 Hz.
  add_test(NAME act_mocap_synthetic COMMAND act_mocap --csv ${CMAKE_CURRENT_BINARY_DIR}/walker_25hz.csv --rate 25)
  set_tests_properties(act_mocap_synthetic PROPERTIES LABELS app ENVIRONMENT "ACT_MOCAP_DIR="
    PASS_REGULAR_EXPRESSION "format +synthetic walker.*frames +2401\n.*never valid +none\n.*\\(501 rows at 25 Hz")
endif()
