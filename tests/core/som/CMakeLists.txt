# Tests of core/som (nicobench_add_test).
nicobench_add_test(som_test
  SOURCES
    batch_trainer_test.cc
    bmu_search_test.cc
    grid_search_test.cc
    online_trainer_test.cc
    som_init_test.cc
    som_map_test.cc
  LIBS nicobench::core)
