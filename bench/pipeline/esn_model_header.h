// What the ESN stage's and the prediction stage's model files (datasets/esn_model_file.h)
// share: the description of one run and context.
#pragma once

#include <string>

#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/esn_stage.h"
#include "datasets/esn_model_file.h"

namespace nicobench::pipeline {

// Everything of a model file but the weights, the test predictions and a prediction readout.
datasets::EsnModel EsnModelHeader(const std::string& run, esn::Context context,
                                  const esn::ReservoirConfig& reservoir, double lambda,
                                  const EsnGrid& grid, const esn::DistanceNormaliser& distance,
                                  const EsnColumnLayout& layout);

}  // namespace nicobench::pipeline
