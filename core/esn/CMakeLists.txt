# core/esn: sources are listed here with target_sources(nicobench_core PRIVATE ...).
target_sources(nicobench_core PRIVATE
  context.cc
  esn_inputs.cc
  fixed_order_product.cc
  imagination.cc
  phase_evaluation.cc
  phase_recognizer.cc
  primitive_prediction.cc
  primitive_stream.cc
  reservoir.cc
  ridge_readout.cc
  state_collection.cc)
