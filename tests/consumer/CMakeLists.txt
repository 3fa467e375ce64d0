# A downstream project: what a flight stack's CMakeLists looks like.
cmake_minimum_required(VERSION 3.25)
project(act_consumer LANGUAGES CXX)
find_package(act 0.1 CONFIG REQUIRED COMPONENTS core)
if(NOT TARGET act::core OR NOT TARGET act::act)
  message(FATAL_ERROR "act::core / act::act missing after find_package(act)")
endif()
add_executable(act_consumer_core_only main.cpp)
target_link_libraries(act_consumer_core_only PRIVATE act::core)

# The umbrella with whatever optional components the install has.
find_package(act 0.1 CONFIG REQUIRED)
add_executable(act_consumer main.cpp)
target_link_libraries(act_consumer PRIVATE act::act)

# The MAVLink codec alone: act::mavlink must bring nothing but the C++17 standard library.
find_package(act 0.1 CONFIG REQUIRED COMPONENTS mavlink)
get_target_property(_act_mavlink_deps act::mavlink INTERFACE_LINK_LIBRARIES)
if(_act_mavlink_deps)
  message(FATAL_ERROR "act::mavlink links ${_act_mavlink_deps}; it must need the standard library only")
endif()
add_executable(act_consumer_mavlink_only mavlink_only.cpp)
target_link_libraries(act_consumer_mavlink_only PRIVATE act::mavlink)
add_custom_command(TARGET act_consumer_mavlink_only POST_BUILD COMMAND act_consumer_mavlink_only)
