add_executable(bench_refinement bench_refinement.cpp)
target_link_libraries(bench_refinement PRIVATE benchmark::benchmark act::core act_warnings)
