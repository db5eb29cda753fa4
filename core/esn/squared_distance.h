#pragma once

#include <cmath>

namespace nicobench::esn {

// One SOM neuron's squared distance to x: an explicit FMA per feature, in feature order, so
// the compiler cannot contract or split it differently in the BMU searches that use it, and
// they all give the same bits. `stride` steps from one feature of the neuron to the next: 1
// in a row-major codebook, the neuron count in a transposed one.
inline float SquaredDistance(const float* w, long stride, int dims, const float* x) {
  float sum = 0.0f;
  for (int k = 0; k < dims; ++k) {
    const float diff = w[k * stride] - x[k];
    sum = std::fma(diff, diff, sum);
  }
  return sum;
}

}  // namespace nicobench::esn
