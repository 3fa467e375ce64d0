act_add_example(example_refinement main.cpp)
