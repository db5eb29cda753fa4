// Closed-loop generation ("imagination"): after a prefix of a trial (the warm-up plus P
// observed steps, teacher-forced), the ESN runs on its own: at every further step the
// predictor's h = 1 output is snapped to the nearest A-SOM and H-SOM neurons, their weight
// vectors become the next input (the context rows held at their last observed values), and
// the reservoir steps on, until the trial's length. The imagined phase of a step is the
// dominant phase of its BMU pair (NeuronPhaseTable). A greedy Markov rollout (the most
// probable next BMU of each map, from the last observed BMUs) is the baseline. With a
// TransitionSupport, a second closed loop decodes the same readout with the support decoder
// (PrimitivePredictor::SupportBmus at h = 1, the current BMUs those the loop fed back last,
// at first the last observed ones) and feeds those BMUs back instead.
//
// Scores against the trial's true phases after the prefix: the steps until the first wrong
// phase (the whole length if none), and the fraction of the true phase sequence (consecutive
// repeats collapsed) found in order in the imagined one (longest common subsequence of the
// collapsed sequences over the true one's length).
#pragma once

#include <span>
#include <vector>

#include "core/common/parallelism.h"
#include "core/esn/primitive_prediction.h"
#include "core/esn/state_collection.h"

namespace nicobench::esn {

struct ImaginedRun {
  std::vector<int> arm_bmu, hand_bmu, phase;  // [steps - prefix]
  int steps_until_wrong = 0;
  double in_order_fraction = 0.0;
};

struct Imagination {
  int prefix = 0;  // observed steps
  ImaginedRun esn, markov;
  ImaginedRun esn_support;  // the support decoder's loop; empty without a TransitionSupport
};

// @param inputs  the trial's u(t) [D x steps] (its first target_dims rows the BMU vectors);
// @param truth_phase  [steps]. @throws InputError if prefix is outside [1, steps).
Imagination Imagine(const Reservoir& reservoir, const PrimitivePredictor& predictor,
                    const NeuronPhaseTable& phases, const MarkovChain& arm_chain,
                    const MarkovChain& hand_chain, ConstRef<MatrixXf> inputs,
                    const std::vector<int>& arm_bmu, const std::vector<int>& hand_bmu,
                    const std::vector<int>& truth_phase, int prefix,
                    const TransitionSupport* support = nullptr);

// One trial of a batch: the arguments of Imagine that belong to the trial.
struct ImaginationTrial {
  SequenceRef inputs;  // its labels unread
  const std::vector<int>* arm_bmu = nullptr;
  const std::vector<int>* hand_bmu = nullptr;
  const std::vector<int>* truth_phase = nullptr;
};

// Imagine for many trials at once: batches of `batch_size` trials (longest first) advance in
// lockstep, so a step is one matrix-matrix product; the batches are shared among the
// threads. result[i] equals Imagine on trials[i] bit for bit (the reservoir's and readout's
// fixed-order products), for any batch size and thread count. With `support`, each trial's
// two closed loops are two columns of the batches.
// @throws InputError if prefix is outside [1, steps) for a trial.
std::vector<Imagination> ImagineMany(const Reservoir& reservoir,
                                     const PrimitivePredictor& predictor,
                                     const NeuronPhaseTable& phases, const MarkovChain& arm_chain,
                                     const MarkovChain& hand_chain,
                                     std::span<const ImaginationTrial> trials, int prefix,
                                     int batch_size, const Parallelism& parallelism,
                                     const TransitionSupport* support = nullptr);

// The two scores of an imagined phase sequence against the truth (same length).
int StepsUntilWrong(const std::vector<int>& imagined, const std::vector<int>& truth);
double InOrderFraction(const std::vector<int>& imagined, const std::vector<int>& truth);

}  // namespace nicobench::esn
