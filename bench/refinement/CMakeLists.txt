add_executable(bench_refinement bench_refinement.cpp)
target_link_libraries(bench_refinement PRIVATE benchmark::benchmark act::core act_warnings)
add_executable(bench_subject_tracker bench_subject_tracker.cpp)
target_link_libraries(bench_subject_tracker PRIVATE benchmark::benchmark act::core act_warnings)
