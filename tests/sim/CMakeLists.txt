# Tests of sim/ (nicobench_add_test).
add_subdirectory(render)
