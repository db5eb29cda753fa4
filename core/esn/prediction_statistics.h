// The next-primitive readout's training sums, gathered in the recognition readout's own
// lockstep pass and sharing its X^T X.
//
// The prediction readout (primitive_prediction.h) regresses the extended sample
// s = [x(t); u(t); 1] onto y(t) = the SOM rows of u(t+1) .. u(t+H), over the steps that have
// all H targets. Its normal equations are, with a = [x; 1] (the recognition readout's sample):
//   S^T S = [ sum a a^T   sum a u^T ]     S^T Y = [ sum a y^T ]
//           [ sum u a^T   sum u u^T ]             [ sum u y^T ]
// (rows reordered to x, u, 1). The recognition accumulator of the same pass already holds
// sum a a^T over every post-warm-up step; the steps without all H targets (a trial's last
// H, the "tails") are summed apart with the same precision and subtracted. So only the
// narrow blocks sum a [u; y]^T and sum u [u; y]^T (one double GEMM per block of samples)
// and the tails' a a^T are new work: at N = 1,000, D = 31 and 110 outputs, per sample
// about 141 k double and 50 k float multiply-adds, against 523 k double ones for a whole
// double X^T X of the N + D + 1 features.
//
// Precision: the shared block is the recognition accumulator's (kMixed by default: float
// block sums added in double, ridge_readout.h), and so are the narrow blocks: with kMixed
// each block of samples' sum a [u; y]^T and sum u [u; y]^T is one float product, every
// element one FMA chain over the block's samples (FixedOrderProduct), added in double; with
// kDouble they are double products (float samples, exact products), and the equations are
// those of an all-double accumulation up to the rounding of the subtraction.
//
// All sums are additive: Merge adds another pass's (a group, a rank) sums; the order of
// merges fixes the bits.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/esn/reservoir.h"
#include "core/esn/ridge_readout.h"
#include "core/esn/state_collection.h"

namespace nicobench::esn {

class PredictionStatistics {
 public:
  // @param units N. @param inputs D of the u part of the sample (0: the readout sees x
  // only). @param outputs H x target dims. @param bias as the recognition accumulator's.
  // @param precision of the tails' a a^T (the recognition accumulator's) and of the narrow
  // blocks.
  PredictionStatistics(int units, int inputs, int outputs, bool bias, int block = 256,
                       XtxPrecision precision = XtxPrecision::kMixed);

  // A step with all H targets: x [units], u [inputs] (unread when inputs == 0), y [outputs].
  void Add(const float* x, const float* u, const float* y);
  // A step the recognition accumulator adds that lacks some of the H targets.
  void AddTail(const float* x);
  void Flush();
  // this += other (both flushed first). @pre same shape.
  void Merge(PredictionStatistics& other);
  // Back to no samples, memory kept.
  void Reset();

  int units() const { return units_; }
  int inputs() const { return inputs_; }
  int outputs() const { return outputs_; }
  bool bias() const { return bias_; }
  std::int64_t samples() const { return samples_; }
  std::int64_t tail_samples() const { return tail_.samples(); }

  // The sums, after Flush, for a pass whose sums are merged elsewhere (another MPI rank):
  // sum a [u; y]^T, sum u [u; y]^T and the tails' accumulator. FromSums makes statistics
  // holding given sums, which merge as the pass's own would.
  const MatrixXd& cross() const { return cross_; }
  const MatrixXd& side_gram() const { return side_gram_; }
  const RidgeAccumulator& tail() const { return tail_; }
  // @pre cross is [units + bias x inputs + outputs], side_gram [inputs x inputs + outputs],
  // tail an accumulator of units, 1 class and bias (its precision is the statistics').
  static PredictionStatistics FromSums(int units, int inputs, int outputs, bool bias,
                                       MatrixXd cross, MatrixXd side_gram, RidgeAccumulator tail,
                                       std::int64_t samples);

  // The extended readout's normal equations (features units + inputs + bias, rows x, u, 1;
  // solve with SolveRidgeExtended), from these sums and `phase`, the recognition
  // accumulator that saw the same steps (each Add and AddTail step once, in any order).
  // @pre phase has this shape (units, bias, precision) and phase.samples() == samples() +
  // tail_samples() (checked).
  RidgeAccumulator NormalEquations(RidgeAccumulator& phase);

 private:
  int lead() const { return units_ + (bias_ ? 1 : 0); }  // rows of a = [x; 1]
  int side() const { return inputs_ + outputs_; }       // rows of [u; y]
  bool mixed() const { return tail_.precision() == XtxPrecision::kMixed; }

  int units_, inputs_, outputs_;
  bool bias_;
  MatrixXd cross_;          // sum a [u; y]^T  [lead x side]
  MatrixXd side_gram_;      // sum u [u; y]^T  [inputs x side]
  RidgeAccumulator tail_;   // the tails' a a^T (one class)
  // kDouble: the block's samples in double.
  MatrixXd pending_a_;      // [lead x block]
  MatrixXd pending_side_;   // [side x block]
  // kMixed: the block's [x; 1; u] (rows padded to 8 with zeros) and [u; y] in float (one
  // column per sample, transposed at the flush), and their product [stacked rows x side].
  MatrixXf pending_stack_f_;
  MatrixXf pending_side_f_;   // [side x block]
  MatrixXf pending_side_tf_;  // [block x side]
  MatrixXf product_f_;
  int pending_count_ = 0;
  std::int64_t samples_ = 0;
};

// What the prediction readout is trained on: the first `target_dims` rows of u(t+1) ..
// u(t+horizon), from [x(t); u(t)] with `readout_input`, else from x(t).
struct PredictionTargets {
  int target_dims = 0;
  int horizon = 1;
  bool readout_input = true;
};

// Both readouts' sums from one pass.
struct TrainingStatistics {
  RidgeAccumulator phase;           // CollectRidgeStatistics's, bit for bit
  PredictionStatistics prediction;  // its complement for the prediction readout

  void Merge(TrainingStatistics& other) {
    phase.Merge(other.phase);
    prediction.Merge(other.prediction);
  }
  void Reset() {
    phase.Reset();
    prediction.Reset();
  }
  // prediction.NormalEquations(phase).
  RidgeAccumulator PredictionEquations() { return prediction.NormalEquations(phase); }
};

// One lockstep pass over labelled training sequences (the recognition pass of
// CollectRidgeStatistics, with the same groups, blocks and merge order) that also gathers
// the prediction statistics: every post-warm-up step is a recognition sample; the steps t
// with t + horizon < steps are prediction samples, the others tails.
// @throws InputError on mismatched dimensions, labels missing or out of range, horizon < 1
// or target_dims outside 1..input dims.
TrainingStatistics CollectTrainingStatistics(const Reservoir& reservoir,
                                             std::span<const SequenceRef> sequences, int classes,
                                             bool bias, const PredictionTargets& targets,
                                             const LockstepOptions& options,
                                             const Parallelism& parallelism);

// The same pass over the listed groups of LockstepGroups only (indices in [0,
// kLockstepGroups)): one flushed TrainingStatistics per listed group, in list order, as
// CollectGroupRidgeStatistics. CollectTrainingStatistics is their merge over all groups in
// group order, so a data-parallel run that merges everyone's groups in group order gets
// the same bits. @throws InputError as CollectTrainingStatistics.
std::vector<TrainingStatistics> CollectGroupTrainingStatistics(
    const Reservoir& reservoir, std::span<const SequenceRef> sequences, int classes, bool bias,
    const PredictionTargets& targets, const LockstepOptions& options,
    const Parallelism& parallelism, std::span<const int> groups);

}  // namespace nicobench::esn
