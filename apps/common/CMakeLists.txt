# apps/common: what every app shares (header-only, act_apps_common): the command-line
# pieces (exit code 1 for every usage error, CLI11 validators for finite ranges, integers,
# choices mapped to the library's enums, output paths), the clip lookup (files, names in
# $ACT_MOCAP_DIR, the built-in synthetic subjects) and the list of files written.
# An app links it with target_link_libraries(<app> PRIVATE act_apps_common CLI11::CLI11).
add_library(act_apps_common INTERFACE)
target_include_directories(act_apps_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(act_apps_common INTERFACE act::core)
