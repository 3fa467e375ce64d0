add_executable(bench_vehicle bench_vehicle.cpp)
target_link_libraries(bench_vehicle PRIVATE benchmark::benchmark act::vehicle act_warnings)
