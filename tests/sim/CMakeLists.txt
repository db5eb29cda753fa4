# Tests of sim/ (nicobench_add_test).
add_subdirectory(render)
add_subdirectory(model)
add_subdirectory(control)
add_subdirectory(world)
