# Tests of core/features (nicobench_add_test).
nicobench_add_test(core_features_test
  SOURCES
    correlation_test.cc
    feature_selection_test.cc
    moments_test.cc
    ward_linkage_test.cc
  LIBS nicobench::core)
