find_package(CLI11 CONFIG REQUIRED)
add_executable(planning_compare main.cpp)
target_link_libraries(planning_compare PRIVATE act::core act_apps_common act_warnings CLI11::CLI11)
target_include_directories(planning_compare PRIVATE ${PROJECT_SOURCE_DIR}/tests/planning)
if(TARGET act::optimisation)  # the NLopt detour row
  target_link_libraries(planning_compare PRIVATE act::optimisation)
  target_compile_definitions(planning_compare PRIVATE ACT_PLANNING_COMPARE_DETOUR=1)
endif()
