// A reservoir's hyper-parameters (reservoir.h describes how they are used), apart from
// the reservoir itself so that readers of grid files need no Eigen kernels.
#pragma once

#include <cstdint>

namespace nicobench::esn {

struct ReservoirConfig {
  int units = 300;                // N
  double spectral_radius = 0.99;  // rho: target spectral radius of W_res
  double leak = 0.5;              // alpha in (0, 1]
  double input_scaling = 0.5;     // W_in entries uniform in [-input_scaling, input_scaling]
  double connectivity = 0.1;      // share of nonzero W_res entries, (0, 1]; 1 = dense
  std::uint64_t seed = 0;         // run seed
  std::uint64_t run_index = 0;    // which run of a grid: selects the weight streams
};

// @throws InputError naming the field when a value is out of range.
void ValidateReservoirConfig(const ReservoirConfig& config);

}  // namespace nicobench::esn
