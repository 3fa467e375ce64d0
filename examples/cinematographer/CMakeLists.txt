act_add_example(example_cinematographer main.cpp MOCAP)
