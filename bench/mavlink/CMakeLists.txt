add_executable(bench_mavlink bench_mavlink.cpp)
target_link_libraries(bench_mavlink PRIVATE benchmark::benchmark act::mavlink act_warnings)
target_include_directories(bench_mavlink PRIVATE ${PROJECT_SOURCE_DIR}/tests/mavlink)
