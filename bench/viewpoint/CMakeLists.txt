add_executable(bench_viewpoint bench_viewpoint.cpp)
target_link_libraries(bench_viewpoint PRIVATE benchmark::benchmark act::core act_warnings)
target_include_directories(bench_viewpoint PRIVATE ${PROJECT_SOURCE_DIR}/tests/viewpoint)
