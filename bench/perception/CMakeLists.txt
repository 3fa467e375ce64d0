if(NOT TARGET act::perception)  # ACT_WITH_OPENCV=OFF
  return()
endif()
add_executable(bench_perception bench_keypoint_depth.cpp)
target_link_libraries(bench_perception PRIVATE benchmark::benchmark act::core act::perception act_warnings)
target_include_directories(bench_perception PRIVATE ${PROJECT_SOURCE_DIR}/tests/perception)
