act_add_example(example_planning main.cpp)
