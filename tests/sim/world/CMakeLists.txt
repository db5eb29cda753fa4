nicobench_add_test(sim_world_test
  SOURCES pick_test.cc
  LIBS nicobench::sim)
