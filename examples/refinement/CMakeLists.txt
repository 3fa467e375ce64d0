act_add_example(example_refinement main.cpp)
act_add_example(example_subjects subjects.cpp)
