// Closed-loop generation ("imagination"): after a prefix of a trial (the warm-up plus P
// observed steps, teacher-forced), the ESN runs on its own: at every further step the
// predictor's h = 1 output is snapped to the nearest A-SOM and H-SOM neurons, their weight
// vectors become the next input (the context rows held at their last observed values), and
// the reservoir steps on, until the trial's length. The imagined phase of a step is the
// dominant phase of its BMU pair (NeuronPhaseTable). A greedy Markov rollout (the most
// probable next BMU of each map, from the last observed BMUs) is the baseline.
//
// Scores against the trial's true phases after the prefix: the steps until the first wrong
// phase (the whole length if none), and the fraction of the true phase sequence (consecutive
// repeats collapsed) found in order in the imagined one (longest common subsequence of the
// collapsed sequences over the true one's length).
#pragma once

#include <vector>

#include "core/esn/primitive_prediction.h"

namespace nicobench::esn {

struct ImaginedRun {
  std::vector<int> arm_bmu, hand_bmu, phase;  // [steps - prefix]
  int steps_until_wrong = 0;
  double in_order_fraction = 0.0;
};

struct Imagination {
  int prefix = 0;  // observed steps
  ImaginedRun esn, markov;
};

// @param inputs  the trial's u(t) [D x steps] (its first target_dims rows the BMU vectors);
// @param truth_phase  [steps]. @throws InputError if prefix is outside [1, steps).
Imagination Imagine(const Reservoir& reservoir, const PrimitivePredictor& predictor,
                    const NeuronPhaseTable& phases, const MarkovChain& arm_chain,
                    const MarkovChain& hand_chain, ConstRef<MatrixXf> inputs,
                    const std::vector<int>& arm_bmu, const std::vector<int>& hand_bmu,
                    const std::vector<int>& truth_phase, int prefix);

// The two scores of an imagined phase sequence against the truth (same length).
int StepsUntilWrong(const std::vector<int>& imagined, const std::vector<int>& truth);
double InOrderFraction(const std::vector<int>& imagined, const std::vector<int>& truth);

}  // namespace nicobench::esn
