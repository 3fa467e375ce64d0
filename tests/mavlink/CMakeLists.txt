# act::mavlink tests (the codec links nothing but the standard library; act_add_test adds act::core).
act_add_test(NAME test_mavlink_codec SOURCES test_mavlink_codec.cpp LIBS act::mavlink)
act_add_test(NAME test_mavlink_roundtrip SOURCES test_mavlink_roundtrip.cpp LIBS act::mavlink)
act_add_test(NAME test_mavlink_fuzz SOURCES test_mavlink_fuzz.cpp LIBS act::mavlink)

# act::mavlink against node-mavlink (tests/mavlink/node): fails, never skips, without node.
act_add_test(NAME test_mavlink_node SOURCES test_mavlink_node.cpp LIBS act::mavlink TIMEOUT 300)
target_compile_definitions(test_mavlink_node PRIVATE ACT_MAVLINK_NODE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/node"
                           ACT_MAVLINK_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(test_mavlink_node PROPERTIES LABELS node)

# The libFuzzer harness's own checks over its seed corpus and regression inputs.
act_add_test(NAME test_mavlink_fuzz_replay
             SOURCES test_mavlink_fuzz_replay.cpp ${PROJECT_SOURCE_DIR}/fuzz/fuzz_mavlink_parser.cpp LIBS act::mavlink)
target_compile_definitions(test_mavlink_fuzz_replay PRIVATE
  ACT_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/fuzz/corpus/mavlink_parser"
  ACT_FUZZ_REGRESSION_DIR="${PROJECT_SOURCE_DIR}/fuzz/regressions/mavlink_parser")
