act_add_test(NAME test_planning_min_snap SOURCES test_min_snap.cpp)
act_add_test(NAME test_planning_certify SOURCES test_certify.cpp)
act_add_test(NAME test_planning_replanner SOURCES test_replanner.cpp)
act_add_test(NAME test_planning_property SOURCES test_property.cpp TIMEOUT 600)
