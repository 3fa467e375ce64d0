add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE benchmark::benchmark act::core act_warnings)
target_include_directories(bench_planning PRIVATE ${PROJECT_SOURCE_DIR}/tests/planning)
