#include "bench/pipeline/esn_model_header.h"

namespace nicobench::pipeline {

datasets::EsnModel EsnModelHeader(const std::string& run, esn::Context context,
                                  const esn::ReservoirConfig& reservoir, double lambda,
                                  const EsnGrid& grid, const esn::DistanceNormaliser& distance,
                                  const EsnColumnLayout& layout) {
  datasets::EsnModel m;
  m.run = run;
  m.context = context;
  m.reservoir = reservoir;
  m.lambda = lambda;
  m.bias = grid.readout_bias;
  m.stride = grid.stride;
  m.warmup_steps = grid.warmup_steps;
  m.distance = distance;
  m.arm_features = layout.arm_names;
  m.hand_features = layout.hand_names;
  m.input_layout = InputLayoutText(layout, context);
  return m;
}

}  // namespace nicobench::pipeline
