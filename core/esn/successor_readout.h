// The successor readout: a next-primitive predictor that estimates the mode, not the mean.
//
// The prediction readout (primitive_prediction.h) regresses the BMU weight vectors at t+h,
// which estimates their conditional mean; the nearest neuron to a mean often is none of
// the neurons the trajectory moves to, so its top-1 loses to the Markov chain (README, "Why
// prediction loses top-1 at h = 1"). This readout instead regresses, for each map and each
// h = 1..H, the one-hot code of the BMU at t+h (a linear probability model; its argmax is
// the predicted BMU), from
//   f(t) = [x(t); u(t); 1; e(BMU(t))],
// the extended state of the prediction readout plus the one-hot code e of the map's current
// BMU. Without [x; u] (the ablation) its scores are, up to lambda, the training steps'
// lag-h successor frequencies of the current neuron, so its argmax is a Markov predictor
// counted at lag h: the readout contains one, and the state's weights are what it adds.
//
// Normal equations, per map (K neurons, F = N + D + 1 state features, lambda on every
// diagonal element as in Eq. 4):
//   [ G + lambda I   B            ] [ W_s ]   [ C ]         G = sum s s^T      [F x F]
//   [ B^T            diag(n) + lI ] [ W_e ] = [ T ]         B = sum s e^T      [F x K]
// with s = [x; u; 1], n the current-BMU counts, C = sum s y^T [F x H K] and T = sum e y^T
// (the lag-h transition counts, [K x H K]), y the H stacked one-hot targets. The e block is
// diagonal, so it is eliminated: with D = diag(n) + lambda I,
//   (G + lambda I - B D^-1 B^T) W_s = C - B D^-1 T,     W_e = D^-1 (T - B^T W_s).
// G is summed like the recognition readout's X^T X (RidgeAccumulator, kMixed); B, C and
// the counts in double, one sample at a time. All sums are merged in group order (lockstep
// groups, state_collection.h), so the readout does not depend on the thread count.
//
// Scores: W_s^T s through RidgeReadout's fixed-order product on the state columns, plus the
// current BMU's row of W_e (stored as a column of W_e^T); argmax over the map's neurons per
// h, ties to the lowest.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/esn/primitive_prediction.h"
#include "core/esn/reservoir.h"
#include "core/esn/ridge_readout.h"
#include "core/esn/state_collection.h"

namespace nicobench::esn {

// One map's sums (the file comment's G, B, n, C, T).
class SuccessorStatistics {
 public:
  // @param state_features  N + D (the bias is appended). @param neurons K. @param horizon H.
  SuccessorStatistics(int state_features, int neurons, int horizon);

  // One sample: s [state_features] = [x(t); u(t)], the BMU at t, and the BMUs at t+1..t+H.
  // @pre 0 <= current, next[h] < neurons.
  void Add(const float* s, int current, const int* next);
  // this += other. @pre same shape.
  void Merge(SuccessorStatistics& other);
  void Reset();

  int state_features() const { return state_features_; }
  int neurons() const { return neurons_; }
  int horizon() const { return horizon_; }
  std::int64_t samples() const { return gram_.samples(); }

  // Solves the normal equations. W_s comes back as a RidgeReadout of the extended state
  // (units, inputs = state_features - units, bias) with H K outputs (column (h - 1) K + j:
  // neuron j at horizon h), W_e transposed, [H K x K] float.
  // @throws InputError if lambda < 0 or no sample was added.
  struct Solution;
  Solution Solve(int units, double lambda);

 private:
  int state_features_, neurons_, horizon_;
  RidgeAccumulator gram_;    // G (one dummy class)
  MatrixXd by_current_;      // B [F x K]
  MatrixXd by_next_;         // C [F x H K]
  VectorXd current_counts_;  // n [K]
  // T as (current * H K + column) keys, one per sample and h; counted at Solve.
  std::vector<std::int64_t> transitions_;
  VectorXd sample_;  // [F] the sample in double, bias included
};

struct SuccessorStatistics::Solution {
  RidgeReadout state;  // W_s
  MatrixXf current;    // W_e^T [H K x K]: the column of a current BMU holds its scores
};

// A trial as the successor readout reads it.
struct SuccessorTrial {
  SequenceRef inputs;                         // u(t); labels unread
  const std::vector<int>* arm_bmu = nullptr;  // [steps]
  const std::vector<int>* hand_bmu = nullptr;
};

// Both maps' solutions.
class SuccessorReadout {
 public:
  SuccessorReadout(SuccessorStatistics::Solution arm, SuccessorStatistics::Solution hand,
                   int horizon);
  int horizon() const { return horizon_; }
  int arm_neurons() const { return static_cast<int>(arm_.current.cols()); }
  int hand_neurons() const { return static_cast<int>(hand_.current.cols()); }
  const SuccessorStatistics::Solution& arm() const { return arm_; }
  const SuccessorStatistics::Solution& hand() const { return hand_; }
  // The predicted BMUs at t+1..t+H of n state columns (reservoir layout, leading dimension
  // ldz) whose current BMUs are arm_now[j], hand_now[j]: arm[j * H + h - 1], hand[...].
  void Predict(const float* z, int ldz, int n, const int* arm_now, const int* hand_now, int* arm,
               int* hand) const;

 private:
  static void PredictMap(const SuccessorStatistics::Solution& map, int horizon, const float* z,
                         int ldz, int n, const int* now, int* out, std::vector<float>& scores);
  SuccessorStatistics::Solution arm_, hand_;
  int horizon_;
};

// The training pass over the trials' post-warm-up steps t with t + H < steps (the
// prediction readout's samples), in the lockstep groups, merged in group order.
// @throws InputError on mismatched dimensions or BMUs out of range, horizon < 1.
// With `state` false (the ablation), the samples' [x; u] are zeros: the readout sees [1; e]
// only, its state weights solve to zero, and it is the lag-h successor table of the chain.
SuccessorReadout TrainSuccessorReadout(const Reservoir& reservoir,
                                       std::span<const SuccessorTrial> trials, int arm_neurons,
                                       int hand_neurons, int horizon, double lambda,
                                       const LockstepOptions& options,
                                       const Parallelism& parallelism, bool state = true);

// Top-1 per horizon over every post-warm-up step t and h with t + h < steps (the prediction
// readout's scored steps), beside persistence and the Markov chains on the same steps.
struct SuccessorHorizon {
  int horizon = 0;
  std::int64_t samples = 0;
  double arm_top1 = 0.0, hand_top1 = 0.0;
  double markov_arm_top1 = 0.0, markov_hand_top1 = 0.0;
  double persistence_arm_top1 = 0.0, persistence_hand_top1 = 0.0;
};
std::vector<SuccessorHorizon> EvaluateSuccessorReadout(
    const Reservoir& reservoir, const SuccessorReadout& readout,
    std::span<const SuccessorTrial> trials, const MarkovChain& arm_chain,
    const MarkovChain& hand_chain, const LockstepOptions& options, const Parallelism& parallelism);

}  // namespace nicobench::esn
