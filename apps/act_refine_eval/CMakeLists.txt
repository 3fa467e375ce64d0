find_package(CLI11 CONFIG REQUIRED)
add_executable(act_refine_eval main.cpp)
target_link_libraries(act_refine_eval PRIVATE act::core act_apps_common act_warnings CLI11::CLI11)
