add_executable(bench_mocap bench_mocap.cpp)
target_link_libraries(bench_mocap PRIVATE benchmark::benchmark act::core act_warnings)
# The clip directory: the ACT_MOCAP_DIR environment variable at run time, else this cache value.
target_compile_definitions(bench_mocap PRIVATE ACT_MOCAP_DIR_DEFAULT="${ACT_MOCAP_DIR}")
