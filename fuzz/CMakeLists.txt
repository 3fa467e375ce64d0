# fuzz/: one libFuzzer harness per parser, found by name. Every fuzz/fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput; its seeds are fuzz/corpus/<name>/, every input that ever failed is
# kept in fuzz/regressions/<name>/, and fuzz/<name>.dict (optional) is its dictionary. A new
# harness joins by being there: no edit here (docs/fuzzing.md). A harness that needs an
# optional component says so on a line "// fuzz-needs: act::perception" and is skipped
# when that target does not exist.
#
#  * Builds with tests (any compiler; default and asan presets): fuzz_<name>_replay, the
#    harness linked with replay_main.cpp, and the CTest test of that name, which replays the
#    regressions and the seeds (under ASan+UBSan in the asan preset).
#  * ACT_BUILD_FUZZERS=ON (clang; the fuzz preset): fuzz_<name>, the libFuzzer binary
#    (-fsanitize=fuzzer,address,undefined), and the CTest test fuzz_<name>_run (label fuzz),
#    which fuzzes for ACT_FUZZ_SECONDS from the seeds and the regressions; a finding fails it
#    and leaves the input in build-fuzz/fuzz/work/<name>/artifacts/.
file(GLOB harnesses CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
list(SORT harnesses)
if(ACT_BUILD_TESTS)
  add_library(act_fuzz_replay_main OBJECT replay_main.cpp)  # compiled once for every replay driver
  target_link_libraries(act_fuzz_replay_main PRIVATE act_warnings)
  target_compile_features(act_fuzz_replay_main PRIVATE cxx_std_17)  # clang 14 defaults to C++14
endif()
foreach(src IN LISTS harnesses)
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${stem})
  file(STRINGS ${src} needs REGEX "^// fuzz-needs:")
  set(missing "")
  foreach(line IN LISTS needs)
    string(REGEX REPLACE "^// fuzz-needs:[ ]*" "" targets "${line}")
    separate_arguments(targets)
    foreach(t IN LISTS targets)
      if(NOT TARGET ${t})
        list(APPEND missing ${t})
      endif()
    endforeach()
  endforeach()
  if(missing)
    message(STATUS "act: ${stem} needs ${missing}; skipped")
    continue()
  endif()
  set(inputs "")
  foreach(d regressions/${name} corpus/${name})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${d})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/${d})
    endif()
  endforeach()

  if(ACT_BUILD_TESTS)
    add_executable(${stem}_replay ${src} $<TARGET_OBJECTS:act_fuzz_replay_main>)
    target_link_libraries(${stem}_replay PRIVATE act::act act_warnings)
    add_test(NAME ${stem}_replay COMMAND ${stem}_replay ${inputs})
    set_tests_properties(${stem}_replay PROPERTIES LABELS "fuzz-replay" TIMEOUT 300)
  endif()

  if(ACT_BUILD_FUZZERS)
    add_executable(${stem} ${src})
    target_compile_options(${stem} PRIVATE -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                                           -fno-omit-frame-pointer)
    target_link_options(${stem} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${stem} PRIVATE act::act act_warnings)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
    file(MAKE_DIRECTORY ${work}/corpus ${work}/artifacts)
    set(dict "")
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
      set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    endif()
    # New inputs go to the build's work corpus (the first directory); the committed seeds and
    # regressions are read only.
    add_test(NAME ${stem}_run
             COMMAND ${stem} -max_total_time=${ACT_FUZZ_SECONDS} -max_len=${ACT_FUZZ_MAX_LEN} -timeout=10
                     -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${work}/artifacts/ ${dict}
                     ${work}/corpus ${inputs})
    math(EXPR timeout "${ACT_FUZZ_SECONDS} + 120")
    set_tests_properties(${stem}_run PROPERTIES LABELS fuzz TIMEOUT ${timeout})
  endif()
endforeach()
