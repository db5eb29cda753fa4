nicobench_add_test(sim_world_test
  SOURCES world_test.cc pick_test.cc
  LIBS nicobench::sim)
