# One subdirectory per app or module; each owns its CMakeLists.txt.
act_add_module_subdirectories()
