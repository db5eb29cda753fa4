// Training configuration shared by the online (Kohonen, paper Eq. 1) and batch trainers.
//
// The paper gives only the grid sizes. Our defaults (DefaultSomConfig) and why:
//   epochs 10                      - QE stops improving markedly after ~10 passes;
//   sigma max(rows,cols)/2 -> 1    - starts global (orders the map), ends with direct
//                                    neighbours only (fine detail), exponential decay;
//   alpha 0.5 -> 0.01 (online)     - the classic range, exponential decay per sample;
//   PCA initialisation             - starts ordered, so batch training cannot twist;
//   neighbourhood cutoff 3 sigma   - online updates skip neurons where h < exp(-4.5).
#pragma once

#include <cstdint>
#include <string>

#include "core/som/som_map.h"

namespace nicobench::som {

// A value decaying from `start` (t = 0) to `end` (t = 1).
struct Schedule {
  enum class Kind {
    kLinear,       // start + (end - start) t
    kExponential,  // start (end / start)^t; needs start, end > 0
  };
  double start = 1.0;
  double end = 1.0;
  Kind kind = Kind::kExponential;

  // @pre t in [0, 1].
  double At(double t) const;
};

std::string ScheduleKindName(Schedule::Kind kind);
// @throws InputError naming `field` unless name is "linear" or "exponential".
Schedule::Kind ParseScheduleKind(const std::string& name, const std::string& field);

enum class Initialisation {
  kRandomSamples,  // each neuron copies a training sample drawn with Rng(seed, kSomInit)
  kPca,            // plane of the two leading principal components, +-sqrt(eigenvalue)
};
std::string InitialisationName(Initialisation init);
Initialisation ParseInitialisation(const std::string& name, const std::string& field);

enum class Algorithm {
  kOnline,  // per-sample Kohonen rule (Eq. 1), sequential
  kBatch,   // batch SOM: per epoch, neighbourhood-weighted means of the samples (parallel)
};
std::string AlgorithmName(Algorithm algorithm);
Algorithm ParseAlgorithm(const std::string& name, const std::string& field);

struct SomConfig {
  int rows = 1;
  int cols = 1;
  Topology topology = Topology::kRectangular;
  Algorithm algorithm = Algorithm::kBatch;
  Initialisation initialisation = Initialisation::kPca;
  int epochs = 10;
  // Learning rate alpha(n) of Eq. 1, over the training steps n (online only; the batch
  // rule has no learning rate).
  Schedule alpha{0.5, 0.01, Schedule::Kind::kExponential};
  // Gaussian neighbourhood width in grid cells: h = exp(-dist^2 / (2 sigma^2)). Online:
  // decays per sample; batch: per epoch (epoch e uses t = e / (epochs - 1)).
  Schedule sigma{1.0, 1.0, Schedule::Kind::kExponential};
  // Online only: neurons further than cutoff * sigma from the BMU are not updated.
  double neighbourhood_cutoff = 3.0;
  std::uint64_t seed = 0;
  // Compute QE and TE on the training data after every epoch (one extra BMU pass for
  // the online trainer; almost free for the batch trainer).
  bool record_history = true;

  SomGrid grid() const { return SomGrid(rows, cols, topology); }
  // @throws InputError naming the offending field.
  void Validate() const;
};

// The documented defaults above for a rows x cols map.
SomConfig DefaultSomConfig(int rows, int cols, Algorithm algorithm = Algorithm::kBatch);
// The paper's two maps: A-SOM 35x35 (arm, d = 13) and H-SOM 18x18 (hand, d = 9).
SomConfig ArmSomConfig(Algorithm algorithm = Algorithm::kBatch);
SomConfig HandSomConfig(Algorithm algorithm = Algorithm::kBatch);

}  // namespace nicobench::som
