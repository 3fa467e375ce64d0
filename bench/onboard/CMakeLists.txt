add_executable(bench_onboard bench_onboard.cpp)
target_link_libraries(bench_onboard PRIVATE benchmark::benchmark act::onboard act_warnings)
target_include_directories(bench_onboard PRIVATE ${PROJECT_SOURCE_DIR}/tests/onboard ${PROJECT_SOURCE_DIR}/tests)
