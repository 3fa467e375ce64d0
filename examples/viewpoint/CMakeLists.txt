act_add_example(example_viewpoint main.cpp)
