# Tests of sim/ (nicobench_add_test).
# Issue 4 (actions engineer): actions, logger, generator.
include(control/actions.cmake)
add_subdirectory(logger)
add_subdirectory(generator)
