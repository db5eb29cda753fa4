// Helpers shared by the trainer tests.
#pragma once

#include "core/som/som_map.h"

namespace nicobench::som::testing {

// True when the 1-D codebook of a 1 x K map is strictly monotonic along the grid,
// measured along `direction`.
inline bool IsOrderedAlong(const SomMap& map, const VectorXf& direction) {
  const Eigen::VectorXf projection = direction.transpose() * map.codebook();
  bool increasing = true, decreasing = true;
  for (Eigen::Index j = 0; j + 1 < projection.size(); ++j) {
    increasing = increasing && projection(j + 1) > projection(j);
    decreasing = decreasing && projection(j + 1) < projection(j);
  }
  return increasing || decreasing;
}

}  // namespace nicobench::som::testing
