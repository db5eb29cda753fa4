# Tests of core/esn (nicobench_add_test).
nicobench_add_test(core_esn_test
  SOURCES
    esn_input_variant_test.cc
    esn_inputs_test.cc
    fixed_order_product_test.cc
    phase_evaluation_test.cc
    phase_recognizer_test.cc
    prediction_statistics_test.cc
    primitive_prediction_test.cc
    reservoir_test.cc
    ridge_readout_test.cc
    state_collection_test.cc
    successor_readout_test.cc
  LIBS nicobench::core)
