// Small synthetic data sets for the SOM tests (deterministic, from nicobench::Rng).
#pragma once

#include <cstdint>

#include "core/common/eigen_types.h"
#include "core/common/random.h"

namespace nicobench::som::testing {

// n points on the segment from -1 to 1 along a fixed direction in `dim` dimensions,
// positions drawn uniformly.
inline MatrixXf PointsOnLine(int n, int dim, std::uint64_t seed) {
  Rng rng(seed, 7);
  VectorXf direction = VectorXf::LinSpaced(dim, 1.0f, 2.0f);
  direction.normalize();
  MatrixXf x(dim, n);
  for (int i = 0; i < n; ++i) x.col(i) = static_cast<float>(rng.Uniform(-1, 1)) * direction;
  return x;
}

// n points from `clusters` isotropic Gaussian blobs (std 0.3) in `dim` dimensions.
inline MatrixXf GaussianBlobs(int n, int dim, int clusters, std::uint64_t seed) {
  Rng rng(seed, 11);
  MatrixXf centres(dim, clusters);
  for (int c = 0; c < clusters; ++c) {
    for (int f = 0; f < dim; ++f) centres(f, c) = static_cast<float>(rng.Uniform(-3, 3));
  }
  MatrixXf x(dim, n);
  for (int i = 0; i < n; ++i) {
    const int c = static_cast<int>(rng.UniformInt(clusters));
    for (int f = 0; f < dim; ++f) x(f, i) = centres(f, c) + 0.3f * static_cast<float>(rng.Normal());
  }
  return x;
}

}  // namespace nicobench::som::testing
