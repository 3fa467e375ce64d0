# One subdirectory per module; each owns its CMakeLists.txt.
foreach(module core mocap refinement viewpoint planning cinematographer sim vehicle perception optimisation mavlink onboard)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The package test: install this build into a temporary prefix, then configure, build
# and run a tiny consumer that uses find_package(act CONFIG) (tests/consumer/).
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DACT_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 LABELS package)
