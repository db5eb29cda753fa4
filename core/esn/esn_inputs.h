// The ESN's inputs (paper Sec. 4.2): the dataset subsampled at a stride of 5 frames; at
// each step the raw arm and hand features are z-scored with the SOMs' training statistics,
// mapped to their best-matching units, and the two BMU weight vectors are concatenated;
// the contexts append the action one-hot, the normalised palm-object distance and the
// contact flag. Also the stratified train/test split over trials.
//
// Input layout of one step u(t) (rows):
//   [0, d_A)            A-SOM BMU weight vector (z-scored units of the A-SOM)
//   [d_A, d_A + d_H)    H-SOM BMU weight vector
//   ctx-act, ctx-all:   + 7 rows, action one-hot (vocabulary order)
//   ctx-dst, ctx-all:   + 1 row, palm-object distance z-scored with the mean and standard
//                       deviation of the training trials' subsampled steps
//   ctx-all:            + 1 row, object contact flag (0 or 1)
// With the paper's 13 + 9 features: ctx-no 22, ctx-act 29, ctx-dst 30, ctx-all 31 dims.
// Contexts are cumulative as in the paper (ctx-dst includes the action one-hot).
//
// Ablations (InputVariant; the default is the paper's input above) replace the first
// block, the SOM part, and keep the context rows after it:
//   maps:      kBoth (A-SOM then H-SOM), kArm (A-SOM only), kHand (H-SOM only), kCombined
//              (one SOM on the concatenated arm + hand features, z-scored with its stats)
//   som_input: kBmuWeights  the BMU weight vector of each map used (d_A, d_H, d_A + d_H)
//              kRawFeatures the step's raw features z-scored with the map's training
//                           statistics, no BMU at all (d_A, d_H, d_A + d_H: the same size
//                           as kBmuWeights; kCombined gives the same rows as kBoth)
//              kBmuOneHot   a one-hot of each map's BMU index (K_A, K_H, K_A + K_H, K_C
//                           rows: the neuron counts)
// Paper maps (13-D 35x35, 9-D 18x18, combined 22-D 39x39), ctx-no: weights or raw 22 (both,
// combined), 13 (arm), 9 (hand); one-hot 1,549 (both), 1,225 (arm), 324 (hand), 1,521
// (combined).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/label_counts.h"
#include "core/esn/context.h"
#include "core/esn/input_columns.h"

namespace nicobench::esn {

inline constexpr int kDefaultStride = 5;
inline constexpr int kDefaultWarmupSteps = 5;

enum class MapSet { kBoth, kArm, kHand, kCombined };
enum class SomInput { kBmuWeights, kRawFeatures, kBmuOneHot };
// "both", "arm", "hand", "combined"; "bmu_weights", "raw_features", "bmu_one_hot".
std::string_view MapSetName(MapSet maps);
std::string_view SomInputName(SomInput input);
// @throws InputError naming `where` for another name.
MapSet ParseMapSet(std::string_view name, std::string_view where);
SomInput ParseSomInput(std::string_view name, std::string_view where);

// Which SOM part drives the reservoir (the file comment's table).
struct InputVariant {
  MapSet maps = MapSet::kBoth;
  SomInput som_input = SomInput::kBmuWeights;
  bool IsDefault() const { return maps == MapSet::kBoth && som_input == SomInput::kBmuWeights; }
};

// One SOM as the ESN sees it: plain data, no training state.
struct SomCodebook {
  MatrixXf codebook;  // [d x K], one neuron's weight vector per column (z-scored units)
  VectorXf mean;      // [d] z-score mean of the raw features (the SOM's training statistics)
  VectorXf stddev;    // [d] z-score standard deviation, > 0
  int dims() const { return static_cast<int>(codebook.rows()); }
  int neurons() const { return static_cast<int>(codebook.cols()); }
};
// @throws InputError naming `name` on empty or inconsistent data or stddev <= 0.
void ValidateSomCodebook(const SomCodebook& som, std::string_view name);

// The BMU of one z-scored sample: argmin_i ||w_i - x||^2 over columns, ties to the lowest
// index. Exact per-sample loop (no GEMM expansion; the squared distance is one FMA per
// feature in feature order), so batch and streaming agree bit for bit.
int FindBmu(const SomCodebook& som, const float* z_scored);

// FindBmu restricted to the neurons `among` (ascending, may be empty) and `also` (one more
// neuron, anywhere in that order; -1: none): the same squared distances, ties to the lowest
// index, so over all neurons it is FindBmu. @return -1 when both are empty.
int FindBmuAmong(const SomCodebook& som, std::span<const int> among, int also,
                 const float* z_scored);

// FindBmu on the transposed codebook wt [neurons x dims] (column-major: feature k of all
// neurons contiguous): the prediction decoders' nearest-neuron kernel on one query
// (NearestNeuronsMany, simd_kernels.h: 8 or 16 neurons per instruction, each lane FindBmu's
// FMA chain, groups abandoned once none of their partial sums can win, the lanes merged with
// FindBmu's tie rule), so the result is FindBmu's, bit for bit. A `guess` neuron (e.g. the
// previous step's BMU) bounds the search from the start; no guess changes the result.
// @pre dims >= 1, neurons >= 1, guess < neurons (-1: none).
int FindBmuTransposed(const float* wt, int neurons, int dims, const float* z_scored,
                      int guess = -1);

// Per-step raw values of one trial after subsampling (one step per column). Under mpirun a
// rank holds the features of its own rows' trials only; the others' `arm` and `hand` have
// no rows (bench/pipeline/distributed_esn.h).
struct RawTrialSteps {
  int trial_id = 0;        // index of the trial in the dataset
  int action = 0;          // 0..6
  std::vector<int> frame;  // [steps] frame index within the trial (0, stride, 2 stride, ...)
  std::vector<int> phase;  // [steps] ground-truth phase 0..26
  MatrixXf arm;            // [d_A x steps] raw arm features
  MatrixXf hand;           // [d_H x steps] raw hand features
  VectorXf distance;       // [steps] raw palm-object distance [m]
  VectorXf contact;        // [steps] object contact 0/1
  int steps() const { return static_cast<int>(frame.size()); }
  bool has_features() const { return arm.rows() > 0 || hand.rows() > 0; }
};

// Frame indices kept by subsampling a trial of `length` frames: 0, stride, 2 stride, ...
// (ceil(length / stride) steps). @throws InputError if stride < 1.
std::vector<int> SubsampleFrames(int length, int stride);

// Statistics of the distance context.
struct DistanceNormaliser {
  float mean = 0.0f;
  float stddev = 1.0f;
  float Apply(float raw) const { return (raw - mean) / stddev; }
};
// Mean and (population) standard deviation of `distance` over the given trials' steps;
// stddev falls back to 1 when the distance is constant. @pre trials non-empty.
DistanceNormaliser FitDistanceNormaliser(std::span<const RawTrialSteps> trials,
                                         std::span<const int> which);

// Turns raw per-step values into ESN inputs. Immutable; shared by batch and streaming code.
class InputEncoder {
 public:
  // @throws InputError on invalid codebooks.
  InputEncoder(SomCodebook arm, SomCodebook hand, DistanceNormaliser distance);
  // An ablation's encoder; `combined` is used (and must be valid, with d_A + d_H rows and
  // the concatenated statistics) only with MapSet::kCombined.
  // @throws InputError on invalid codebooks.
  InputEncoder(SomCodebook arm, SomCodebook hand, DistanceNormaliser distance,
               InputVariant variant, SomCodebook combined = {});

  const SomCodebook& arm() const { return arm_; }
  const SomCodebook& hand() const { return hand_; }
  const DistanceNormaliser& distance() const { return distance_; }
  const SomCodebook& combined() const { return combined_; }
  const InputVariant& variant() const { return variant_; }
  // Rows of the SOM part of u(t) (the file comment's table).
  int bmu_dims() const;
  int dims(Context context) const { return bmu_dims() + ContextExtraDims(context); }

  // BMUs of one step from raw features (z-scored here with each SOM's statistics). Guesses
  // (e.g. the previous step's BMUs; -1: none) only speed the searches up (FindBmuTransposed).
  void FindBmus(const float* arm_raw, const float* hand_raw, int* arm_bmu, int* hand_bmu,
                int arm_guess = -1, int hand_guess = -1) const;
  // Writes one step's input u(t) [dims(context)] (layout in the file comment).
  // @pre 0 <= action < 7 when the context uses it; the default InputVariant.
  void WriteInput(Context context, int arm_bmu, int hand_bmu, int action, float distance_raw,
                  float contact, float* u) const;
  // The context rows alone, [ContextExtraDims(context)].
  void WriteContext(Context context, int action, float distance_raw, float contact,
                    float* u) const;

 private:
  SomCodebook arm_;
  SomCodebook hand_;
  MatrixXf arm_t_;   // arm_.codebook^T, for FindBmuTransposed
  MatrixXf hand_t_;  // hand_.codebook^T
  DistanceNormaliser distance_;
  InputVariant variant_;
  SomCodebook combined_;
};

// A trial ready for the reservoir: BMUs of every step (shared by all contexts) and labels.
struct EncodedTrial {
  int trial_id = 0;
  int action = 0;
  std::vector<int> frame;     // [steps]
  std::vector<int> phase;     // [steps]
  std::vector<int> arm_bmu;   // [steps]
  std::vector<int> hand_bmu;  // [steps]
  VectorXf distance;          // [steps] raw
  VectorXf contact;           // [steps]
  // Ablations only (else empty): the combined map's BMUs (MapSet::kCombined), and the
  // z-scored raw features, arm rows then hand rows (SomInput::kRawFeatures).
  std::vector<int> combined_bmu;  // [steps]
  MatrixXf z_features;            // [d_A + d_H x steps]
  int steps() const { return static_cast<int>(frame.size()); }
};

// @throws InputError if the trial's feature rows do not match the encoder's SOMs or a
// label is out of range.
EncodedTrial EncodeTrial(const InputEncoder& encoder, const RawTrialSteps& trial);

// u(t) of an encoded trial in one context, computed from its BMUs at each read
// (input_columns.h), so that no [dims(context) x steps] matrix is kept. Holds references to
// the encoder and the trial.
class EncodedInputColumns final : public InputColumns {
 public:
  EncodedInputColumns(const InputEncoder& encoder, const EncodedTrial& trial, Context context)
      : encoder_(&encoder),
        trial_(&trial),
        context_(context),
        som_rows_(encoder.bmu_dims()),
        rows_(encoder.dims(context)) {}
  int rows() const override { return rows_; }
  int steps() const override { return trial_->steps(); }
  void Write(int t, float* u) const override;

 private:
  const InputEncoder* encoder_;
  const EncodedTrial* trial_;
  Context context_;
  int som_rows_, rows_;
};

// u(t) for every step of a trial: [dims(context) x steps] (EncodedInputColumns's columns).
MatrixXf BuildInputs(const InputEncoder& encoder, const EncodedTrial& trial, Context context);

// Stratified split by action: within each action (in action order) the trial indices are
// shuffled with Rng(seed, Stream::kDatasetSplit) (one generator, actions drawn in order)
// and the first round(train_fraction x count) go to training. Both lists come back sorted.
struct TrialSplit {
  std::vector<int> train;
  std::vector<int> test;
};
// @param actions  the action 0..6 of each trial. @throws InputError on a bad action or
// a fraction outside (0, 1).
TrialSplit StratifiedSplit(std::span<const int> actions, double train_fraction, std::uint64_t seed);

}  // namespace nicobench::esn
