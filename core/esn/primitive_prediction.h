// Next-primitive prediction: a ridge readout that maps the reservoir state at step t to the
// A-SOM and H-SOM BMU weight vectors (z-score units) at steps t+1 .. t+H (one step = one
// stride of frames), and the predicted BMU of each map = the neuron nearest to its part of
// the predicted vector (FindBmu, so batch and streaming agree bit for bit).
//
// Output layout of the readout (rows): horizon h = 1..H occupies [(h-1) d, h d), d = d_A +
// d_H, arm rows first, i.e. the SOM part of u(t+h) (esn_inputs.h) for the default input.
//
// Training samples: every step t >= warm-up with t + H < steps (all H targets exist), from
// the same lockstep pass and split as recognition. Scoring: every step t >= warm-up and every
// h with t + h < steps.
//
// Metrics per horizon: top-1 BMU accuracy of each map and of both, the mean grid distance
// between predicted and true BMU (Euclidean, in neurons, row-major grids), the RMSE of the
// predicted vector against the true BMU vectors (z-units, over the d rows), and the phase
// accuracy: the predicted BMUs' dominant phase (NeuronPhaseTable) against the true phase at
// t+h. The baselines are scored the same way with their neurons' weight vectors as the
// predicted vector: persistence (BMU(t+h) = BMU(t)) and a first-order Markov chain per map.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/esn/esn_inputs.h"
#include "core/esn/reservoir.h"
#include "core/esn/ridge_readout.h"
#include "core/esn/state_collection.h"

namespace nicobench::esn {

inline constexpr int kDefaultHorizon = 5;

// X^T X and X^T Y with Y = the first `target_dims` rows of u(t+1) .. u(t+horizon).
// With `readout_input`, the samples are the extended states [x(t); u(t)] (the accumulator
// has N + D units; solve with SolveRidgeExtended). With `phase_statistics` (its shape:
// units, kPhaseCount, bias) the same pass also adds
// every post-warm-up step with its phase label (the recognition readout's statistics, as
// CollectRidgeStatistics, bit for bit), so recognition and prediction share one reservoir
// pass. Either way the x block of X^T X is the recognition accumulator's, computed with
// phase_statistics->precision() (else options.xtx_precision), see prediction_statistics.h
// (CollectTrainingStatistics is this pass with the sums kept apart, for merging).
// @throws InputError if target_dims exceeds the input rows, horizon < 1, or labels are
// missing when phase statistics are asked for.
RidgeAccumulator CollectPredictionStatistics(const Reservoir& reservoir,
                                             std::span<const SequenceRef> sequences,
                                             int target_dims, int horizon, bool bias,
                                             const LockstepOptions& options,
                                             const Parallelism& parallelism,
                                             bool readout_input = false,
                                             RidgeAccumulator* phase_statistics = nullptr);

struct TransitionSupport;

// Neurons likely near a block (e.g. the same column's decoding at the previous horizon): they
// bound the searches of PrimitivePredictor::NearestAndSupportBmus from the start and change
// no result. -1: none (the current BMUs bound them).
struct DecodeHints {
  int arm = -1, hand = -1, support_arm = -1, support_hand = -1;
};

// The trained predictor: the readout plus the two codebooks it snaps to.
class PrimitivePredictor {
 public:
  // Keeps references to the codebooks. @throws InputError if the readout does not have
  // horizon x (d_A + d_H) outputs.
  PrimitivePredictor(RidgeReadout readout, const SomCodebook& arm, const SomCodebook& hand,
                     int horizon);

  int horizon() const { return horizon_; }
  int target_dims() const { return arm_->dims() + hand_->dims(); }
  const RidgeReadout& readout() const { return readout_; }
  const SomCodebook& arm() const { return *arm_; }
  const SomCodebook& hand() const { return *hand_; }
  // Rows of one column of Outputs (horizon x target_dims, padded to 8).
  int output_rows() const { return readout_.padded_classes(); }

  // Predicted vectors of n state columns (reservoir layout, leading dimension ldz) into
  // out [output_rows() x n].
  void Outputs(const float* z, int ldz, int n, float* out) const;
  // The h = 1 block of Outputs alone, into out [next_rows() x n] (target_dims() rounded up
  // to 8 rows): the same bits as Outputs's first rows, at a fifth of its cost for H = 5.
  void NextOutputs(const float* z, int ldz, int n, float* out) const;
  int next_rows() const { return (target_dims() + 7) / 8 * 8; }
  // The nearest neurons of one horizon's block [target_dims] of an output column (FindBmu's
  // neurons, found 8 at a time on transposed copies of the codebooks); guesses (-1: none)
  // bound the searches and change no result (FindBmuTransposed).
  void NearestBmus(const float* block, int* arm_bmu, int* hand_bmu, int arm_guess = -1,
                   int hand_guess = -1) const;
  // The support decoder: the nearest neurons of the horizon-h block among each chain's
  // neurons reached from the current BMUs in h transitions, plus the current BMUs
  // (FindBmuAmong's distances and ties). @pre both chains cover h and the maps' neurons.
  void SupportBmus(const float* block, int h, int arm_now, int hand_now,
                   const TransitionSupport& support, int* arm_bmu, int* hand_bmu) const;
  // NearestBmus and SupportBmus of one block from one vectorised pass over the neurons that
  // keeps both minima (the same neurons as the two calls, bit for bit, whatever the hints).
  void NearestAndSupportBmus(const float* block, int h, int arm_now, int hand_now,
                             const TransitionSupport& support, int* arm_bmu, int* hand_bmu,
                             int* support_arm_bmu, int* support_hand_bmu,
                             const DecodeHints& hints = {}) const;
  // NearestBmus of `count` blocks (block q at blocks + q * ld), bounded by guesses (neurons,
  // e.g. the BMUs fed back last): each codebook line loaded once for up to 8 blocks, the
  // same neurons as a call per block.
  void NearestBmusOfBlocks(const float* blocks, int ld, int count, const int* arm_guess,
                           const int* hand_guess, int* arm_bmu, int* hand_bmu) const;
  // NearestAndSupportBmus of the blocks of horizons 1..horizons of one output column (block
  // h at column + (h - 1) * target_dims()), hints[h - 1] for horizon h (nullptr: none), into
  // the arrays' elements h - 1: one pass over each codebook for all the horizons, the same
  // neurons as a call per horizon. @pre 1 <= horizons <= horizon().
  void NearestAndSupportBmusOfColumn(const float* column, int horizons, int arm_now, int hand_now,
                                     const TransitionSupport& support, int* arm_bmu, int* hand_bmu,
                                     int* support_arm_bmu, int* support_hand_bmu,
                                     const DecodeHints* hints = nullptr) const;

 private:
  RidgeReadout readout_;
  const SomCodebook* arm_;
  const SomCodebook* hand_;
  MatrixXf arm_t_, hand_t_;  // codebook^T, for FindBmuTransposed
  int horizon_;
};

// Per-step predictions of every post-warm-up step of every sequence: result[i] is
// [output_rows x max(0, steps - warmup)] (same lockstep pass as PredictLockstep). With
// `phase_readout` and `phases`, the same pass also gives Eq. 5's phases (PredictLockstep's
// result).
std::vector<MatrixXf> PredictPrimitivesLockstep(
    const Reservoir& reservoir, const PrimitivePredictor& predictor,
    std::span<const SequenceRef> sequences, const LockstepOptions& options,
    const Parallelism& parallelism, const RidgeReadout* phase_readout = nullptr,
    std::vector<std::vector<int>>* phases = nullptr);

// Phase counts of the neurons on the training steps; the dominant phase of a BMU pair is
// argmax_k (p_A(k) + p_H(k)), p the neuron's normalised counts (ties to the lowest phase;
// -1 when neither neuron won a training step).
class NeuronPhaseTable {
 public:
  NeuronPhaseTable(int arm_neurons, int hand_neurons, int phases = kPhaseCount);
  void Add(int arm_bmu, int hand_bmu, int phase);
  int Dominant(int arm_bmu, int hand_bmu) const;
  const MatrixXd& arm_counts() const { return arm_; }
  const MatrixXd& hand_counts() const { return hand_; }

 private:
  MatrixXd arm_, hand_;              // [neurons x phases]
  MatrixXd arm_share_, hand_share_;  // [phases x neurons]: counts / the neuron's total
  std::vector<char> arm_won_, hand_won_;
};

// A first-order Markov chain over one map's BMU indices, counted on training sequences
// (transitions between consecutive steps). Predict(s, h) is the most probable state after h
// transitions from s (argmax of e_s T^h, ties to the lowest index); a state never left in
// training keeps itself (T row = e_s).
class MarkovChain {
 public:
  // @param sequences  BMU index sequences; @param states  K. @param max_horizon  H.
  // @throws InputError on an index outside [0, K).
  MarkovChain(const std::vector<const std::vector<int>*>& sequences, int states, int max_horizon);
  int Predict(int state, int h) const;
  // The most probable single transition (the greedy rollout's step).
  int Next(int state) const { return Predict(state, 1); }
  // The support of e_s T^h: every state the chain reaches from s in exactly h transitions
  // (ascending; never empty, as every row of T has mass).
  std::span<const int> Reachable(int state, int h) const;
  // Reachable(state, h) and `state` itself as a bit mask over the states: bit s % 64 of word
  // s / 64, mask_words() words (the support decoder's candidates, PrimitivePredictor).
  std::span<const std::uint64_t> SupportMask(int state, int h) const;
  int mask_words() const { return (states_ + 63) / 64; }
  int states() const { return states_; }
  int max_horizon() const { return max_horizon_; }
  std::int64_t transitions() const { return transitions_; }

 private:
  int states_;
  int max_horizon_;
  std::int64_t transitions_ = 0;
  std::vector<int> table_;  // [states x max_horizon], table_[s * H + h - 1]
  // Reachable(s, h) = reachable_[offsets_[k], offsets_[k + 1]), k = s * H + h - 1.
  std::vector<int> reachable_;
  std::vector<std::size_t> reachable_offsets_;
  std::vector<std::uint64_t> support_masks_;  // [states x max_horizon x mask_words()]
};

// The chains of the support decoder: the predicted BMU of each map at horizon h is the
// neuron nearest to its part of the predicted vector among the neurons its chain (counted on
// the training trials) reaches from the current BMU in h transitions, plus the current BMU
// (PrimitivePredictor::SupportBmus). The SOM's BMU sequence moves along observed transitions;
// the readout's vector carries the context the chain does not.
struct TransitionSupport {
  const MarkovChain* arm = nullptr;
  const MarkovChain* hand = nullptr;
};

struct HorizonMetrics {
  int horizon = 0;
  std::int64_t samples = 0;
  double arm_top1 = 0.0, hand_top1 = 0.0, both_top1 = 0.0;
  double arm_grid_distance = 0.0, hand_grid_distance = 0.0;  // mean, neurons
  double rmse = 0.0;                                          // z-units
  double phase_accuracy = 0.0;
  // Where the BMU moves: the share of samples whose true BMU at t+h differs from the BMU at
  // t ("change" samples; persistence is right exactly on the others), and top-1 on them.
  double arm_change_fraction = 0.0, hand_change_fraction = 0.0;
  double arm_change_top1 = 0.0, hand_change_top1 = 0.0;
  // The share of samples whose predicted BMU is the BMU at t (persistence: 1).
  double arm_predicted_stay = 0.0, hand_predicted_stay = 0.0;
  // RMS distance of the predicted vector to the neurons it snaps to (z-units, over the d
  // rows; 0 for the baselines, whose vectors are neurons): how far between neurons it falls.
  double snap_rmse = 0.0;
};

struct PredictionEvaluation {
  std::vector<HorizonMetrics> model, persistence, markov;  // [H] each
  // The same readout decoded on the chains' support (TransitionSupport); empty when the
  // predictions were decoded without one.
  std::vector<HorizonMetrics> support;
};

// What the scoring needs of a test sequence.
struct PredictionTruth {
  const std::vector<int>* arm_bmu = nullptr;  // [steps]
  const std::vector<int>* hand_bmu = nullptr;
  const std::vector<int>* phase = nullptr;
};

// Grid widths (columns) of the two maps, for the grid distance.
struct MapWidths {
  int arm = 1, hand = 1;
};

// The predictions of one test sequence decoded against its truth: for every scored step
// t >= warm-up and every h = 1..H with t + h < steps, in that order (t outer), the
// predicted BMUs (NearestBmus of the h block), the squared error of the predicted vector
// against the true BMUs' weight vectors at t + h, and its squared distance to the predicted
// BMUs' vectors. What the scoring needs of the outputs,
// without keeping them.
// With a TransitionSupport, also the support decoder's BMUs (SupportBmus, the current BMUs
// those of the truth at t) and their squared distance to the vector; else those stay empty.
struct DecodedPredictions {
  std::vector<int> arm_bmu, hand_bmu;
  std::vector<double> squared_error;
  std::vector<double> snap_error;  // squared distance to the predicted BMUs' vectors
  std::vector<int> support_arm_bmu, support_hand_bmu;
  std::vector<double> support_snap_error;
  std::size_t size() const { return arm_bmu.size(); }
  bool has_support() const { return !support_arm_bmu.empty(); }
};

// Appends the decoding of the output column of step t (t >= warm-up) to `out`, with
// `support` also the support decoder's. Called for a sequence's steps in order, the previous
// step's decoding speeds up this one's (DecodeHints); the result never depends on it.
void DecodeOutputColumn(const PrimitivePredictor& predictor, const float* column,
                        const PredictionTruth& truth, int t, DecodedPredictions& out,
                        const TransitionSupport* support = nullptr);

// DecodeOutputColumn over every column of the batch outputs (PredictPrimitivesLockstep).
// @pre predicted[i] has max(0, steps_i - warmup) columns.
std::vector<DecodedPredictions> DecodePredictions(const std::vector<MatrixXf>& predicted,
                                                  std::span<const PredictionTruth> truth,
                                                  const PrimitivePredictor& predictor,
                                                  int warmup_steps, const Parallelism& parallelism,
                                                  const TransitionSupport* support = nullptr);

// The test pass of PredictPrimitivesLockstep that decodes each output column as it is made
// (result[i] equals DecodePredictions of its outputs bit for bit), so the outputs are never
// stored. truth[i] belongs to sequences[i]. With `phase_readout` and `phases`, as there.
std::vector<DecodedPredictions> DecodePrimitivesLockstep(
    const Reservoir& reservoir, const PrimitivePredictor& predictor,
    std::span<const SequenceRef> sequences, std::span<const PredictionTruth> truth,
    const LockstepOptions& options, const Parallelism& parallelism,
    const RidgeReadout* phase_readout = nullptr, std::vector<std::vector<int>>* phases = nullptr,
    const TransitionSupport* support = nullptr);
// The same for the sequences of the listed groups of LockstepGroups only (the others'
// entries are left empty, their phases at -1): a sequence's results do not depend on which
// groups run (PredictLockstep's groups).
std::vector<DecodedPredictions> DecodePrimitivesLockstep(
    const Reservoir& reservoir, const PrimitivePredictor& predictor,
    std::span<const SequenceRef> sequences, std::span<const PredictionTruth> truth,
    const LockstepOptions& options, const Parallelism& parallelism,
    const RidgeReadout* phase_readout, std::vector<std::vector<int>>* phases,
    const TransitionSupport* support, std::span<const int> groups);

// Scores decoded predictions and both baselines (the baselines' vectors are the
// predictor's codebooks' neurons), and the support decoder's BMUs where they were decoded
// (PredictionEvaluation::support; its RMSE is the model's, the vector being the same).
// @pre decoded[i] is DecodePredictions's for truth[i].
// The baselines do not depend on the readout: with `baselines` (an evaluation of the same
// truth, codebooks, chains, phases, widths, warm-up and horizon, e.g. another run's), their
// persistence and Markov scores are taken instead of computed again.
PredictionEvaluation EvaluateDecodedPrediction(const std::vector<DecodedPredictions>& decoded,
                                               std::span<const PredictionTruth> truth,
                                               const PrimitivePredictor& predictor,
                                               const MarkovChain& arm_chain,
                                               const MarkovChain& hand_chain,
                                               const NeuronPhaseTable& phases, MapWidths widths,
                                               int warmup_steps, const Parallelism& parallelism,
                                               const PredictionEvaluation* baselines = nullptr);

// Scores the predictions (PredictPrimitivesLockstep) and both baselines: DecodePredictions
// (with `support`, also the support decoder: PredictionEvaluation::support), then
// EvaluateDecodedPrediction.
// @pre predicted[i] has max(0, steps_i - warmup) columns.
PredictionEvaluation EvaluatePrediction(const std::vector<MatrixXf>& predicted,
                                        std::span<const PredictionTruth> truth,
                                        const PrimitivePredictor& predictor,
                                        const MarkovChain& arm_chain, const MarkovChain& hand_chain,
                                        const NeuronPhaseTable& phases, MapWidths widths,
                                        int warmup_steps, const Parallelism& parallelism,
                                        const TransitionSupport* support = nullptr);

}  // namespace nicobench::esn
