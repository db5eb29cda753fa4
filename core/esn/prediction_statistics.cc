#include "core/esn/prediction_statistics.h"

#include <algorithm>

#include "core/common/check.h"
#include "core/esn/fixed_order_product.h"
#include "core/esn/group_reduction.h"

namespace nicobench::esn {

PredictionStatistics::PredictionStatistics(int units, int inputs, int outputs, bool bias,
                                           int block, XtxPrecision precision)
    : units_(units),
      inputs_(inputs),
      outputs_(outputs),
      bias_(bias),
      tail_(units, 1, bias, block, precision) {
  NB_DEMAND(units >= 1 && inputs >= 0 && outputs >= 1 && block >= 1);
  cross_ = MatrixXd::Zero(lead(), side());
  side_gram_ = MatrixXd::Zero(inputs_, side());
  if (mixed()) {
    const int stacked = (lead() + inputs_ + 7) / 8 * 8;
    pending_stack_f_ = MatrixXf::Zero(stacked, block);
    pending_side_f_ = MatrixXf::Zero(side(), block);
    pending_side_tf_ = MatrixXf::Zero(block, side());
    product_f_.resize(stacked, side());
    return;
  }
  pending_a_.resize(lead(), block);
  pending_side_.resize(side(), block);
}

void PredictionStatistics::Add(const float* x, const float* u, const float* y) {
  if (mixed()) {
    float* a = pending_stack_f_.col(pending_count_).data();
    std::copy_n(x, units_, a);
    if (bias_) a[units_] = 1.0f;
    std::copy_n(u, inputs_, a + lead());
    float* side = pending_side_f_.col(pending_count_).data();
    std::copy_n(u, inputs_, side);
    std::copy_n(y, outputs_, side + inputs_);
    ++samples_;
    if (++pending_count_ == pending_stack_f_.cols()) Flush();
    return;
  }
  double* a = pending_a_.col(pending_count_).data();
  for (int i = 0; i < units_; ++i) a[i] = x[i];
  if (bias_) a[units_] = 1.0;
  double* s = pending_side_.col(pending_count_).data();
  for (int i = 0; i < inputs_; ++i) s[i] = u[i];
  for (int i = 0; i < outputs_; ++i) s[inputs_ + i] = y[i];
  ++samples_;
  if (++pending_count_ == pending_a_.cols()) Flush();
}

void PredictionStatistics::AddTail(const float* x) { tail_.Add(x, 0); }

void PredictionStatistics::Flush() {
  tail_.Flush();
  if (pending_count_ == 0) return;
  if (mixed()) {
    const int stacked = static_cast<int>(pending_stack_f_.rows());
    // The samples' [u; y] as the product's right operand (one transpose per block, not a
    // strided store per value and sample).
    pending_side_tf_.topRows(pending_count_) = pending_side_f_.leftCols(pending_count_).transpose();
    FixedOrderProduct(pending_stack_f_.data(), stacked, pending_side_tf_.data(),
                      static_cast<int>(pending_side_tf_.rows()), product_f_.data(), stacked,
                      stacked, pending_count_, side());
    cross_ += product_f_.topRows(lead()).cast<double>();
    if (inputs_ > 0) side_gram_ += product_f_.middleRows(lead(), inputs_).cast<double>();
    pending_count_ = 0;
    return;
  }
  const auto side = pending_side_.leftCols(pending_count_).transpose();
  cross_.noalias() += pending_a_.leftCols(pending_count_) * side;
  if (inputs_ > 0) {
    side_gram_.noalias() += pending_side_.topLeftCorner(inputs_, pending_count_) * side;
  }
  pending_count_ = 0;
}

void PredictionStatistics::Merge(PredictionStatistics& other) {
  NB_DEMAND(other.units_ == units_ && other.inputs_ == inputs_ && other.outputs_ == outputs_ &&
            other.bias_ == bias_);
  Flush();
  other.Flush();
  cross_ += other.cross_;
  side_gram_ += other.side_gram_;
  tail_.Merge(other.tail_);
  samples_ += other.samples_;
}

PredictionStatistics PredictionStatistics::FromSums(int units, int inputs, int outputs, bool bias,
                                                    MatrixXd cross, MatrixXd side_gram,
                                                    RidgeAccumulator tail, std::int64_t samples) {
  NB_DEMAND(tail.units() == units && tail.classes() == 1 && tail.bias() == bias);
  PredictionStatistics s(units, inputs, outputs, bias, /*block=*/256, tail.precision());
  NB_DEMAND(cross.rows() == s.cross_.rows() && cross.cols() == s.cross_.cols() &&
            side_gram.rows() == s.side_gram_.rows() && side_gram.cols() == s.side_gram_.cols());
  s.cross_ = std::move(cross);
  s.side_gram_ = std::move(side_gram);
  s.tail_ = std::move(tail);
  s.samples_ = samples;
  return s;
}

void PredictionStatistics::Reset() {
  cross_.setZero();
  side_gram_.setZero();
  tail_.Reset();
  pending_count_ = 0;
  samples_ = 0;
}

RidgeAccumulator PredictionStatistics::NormalEquations(RidgeAccumulator& phase) {
  Flush();
  phase.Flush();
  NB_DEMAND(phase.units() == units_ && phase.bias() == bias_ &&
            phase.precision() == tail_.precision());
  NB_DEMAND(phase.samples() == samples_ + tail_.samples());
  const int n = units_, d = inputs_, features = n + d + (bias_ ? 1 : 0);
  // Lower triangles throughout. x rows: sum x x^T over the prediction samples, i.e. over
  // all recognition samples minus the tails.
  const MatrixXd& all = phase.xtx_lower();
  const MatrixXd& tails = tail_.xtx_lower();
  MatrixXd xtx(features, features);
  xtx.topLeftCorner(n, n).triangularView<Eigen::Lower>() =
      all.topLeftCorner(n, n) - tails.topLeftCorner(n, n);
  // u rows: u x^T, then u u^T.
  xtx.block(n, 0, d, n) = cross_.topLeftCorner(n, d).transpose();
  xtx.block(n, n, d, d).triangularView<Eigen::Lower>() = side_gram_.leftCols(d);
  MatrixXd xty(features, outputs_);
  xty.topRows(n) = cross_.topRightCorner(n, outputs_);
  xty.middleRows(n, d) = side_gram_.rightCols(outputs_);
  if (bias_) {
    xtx.block(n + d, 0, 1, n) = all.block(n, 0, 1, n) - tails.block(n, 0, 1, n);
    xtx.block(n + d, n, 1, d) = cross_.block(n, 0, 1, d);
    xtx(n + d, n + d) = all(n, n) - tails(n, n);
    xty.row(n + d) = cross_.block(n, d, 1, outputs_);
  }
  return RidgeAccumulator::FromSums(n + d, bias_, std::move(xtx), std::move(xty), samples_,
                                    phase.precision());
}

namespace {

// The checks of CollectTrainingStatistics and the shape of its statistics.
struct TrainingShape {
  int units, inputs, outputs, classes;
  bool bias;
};

TrainingShape CheckTrainingPass(const Reservoir& reservoir, std::span<const SequenceRef> sequences,
                                int classes, bool bias, const PredictionTargets& targets) {
  NB_THROW_UNLESS(targets.horizon >= 1,
                  "prediction.horizon: expected >= 1, got " << targets.horizon);
  NB_THROW_UNLESS(targets.target_dims >= 1 && targets.target_dims <= reservoir.input_dims(),
                  "prediction: target dims: expected 1.." << reservoir.input_dims() << ", got "
                                                          << targets.target_dims);
  ValidateLockstepSequences(reservoir, sequences, /*need_labels=*/true, classes);
  return {reservoir.units(), targets.readout_input ? reservoir.input_dims() : 0,
          targets.target_dims * targets.horizon, classes, bias};
}

TrainingStatistics MakeTrainingStatistics(const TrainingShape& shape,
                                          const LockstepOptions& options) {
  return TrainingStatistics{RidgeAccumulator(shape.units, shape.classes, shape.bias, /*block=*/256,
                                             options.xtx_precision),
                            PredictionStatistics(shape.units, shape.inputs, shape.outputs,
                                                 shape.bias, /*block=*/256, options.xtx_precision)};
}

// One group's steps into `acc` (flushed).
void RunTrainingGroup(const Reservoir& reservoir, std::span<const SequenceRef> sequences,
                      std::span<const int> group, const PredictionTargets& targets,
                      const LockstepOptions& options, TrainingStatistics& acc) {
  const int horizon = targets.horizon;
  const int target_dims = targets.target_dims;
  const int stride = reservoir.column_stride();
  const int input_row = reservoir.input_row();
  const int warmup = options.warmup_steps;
  VectorXf y(target_dims * horizon), u(reservoir.input_dims());
  RunLockstep(reservoir, sequences, group, options.batch_size,
              [&](int t, int active, const float* z, const int* seq) {
                if (t < warmup) return;
                for (int j = 0; j < active; ++j) {
                  const float* column = z + static_cast<long>(j) * stride;
                  const SequenceRef& s = sequences[seq[j]];
                  acc.phase.Add(column, (*s.labels)[t]);
                  if (t + horizon >= s.steps()) {
                    acc.prediction.AddTail(column);
                    continue;
                  }
                  for (int h = 1; h <= horizon; ++h) {
                    s.Write(t + h, u.data());
                    std::copy_n(u.data(), target_dims, y.data() + (h - 1) * target_dims);
                  }
                  acc.prediction.Add(column, column + input_row, y.data());
                }
              });
  acc.phase.Flush();
  acc.prediction.Flush();
}

}  // namespace

TrainingStatistics CollectTrainingStatistics(const Reservoir& reservoir,
                                             std::span<const SequenceRef> sequences, int classes,
                                             bool bias, const PredictionTargets& targets,
                                             const LockstepOptions& options,
                                             const Parallelism& parallelism) {
  const TrainingShape shape = CheckTrainingPass(reservoir, sequences, classes, bias, targets);
  const std::vector<std::vector<int>> groups = LockstepGroups(sequences, options.batch_size);
  return ReduceGroupsInOrder<TrainingStatistics>(
      kLockstepGroups, parallelism, [&] { return MakeTrainingStatistics(shape, options); },
      [&](int g, TrainingStatistics& acc) {
        RunTrainingGroup(reservoir, sequences, groups[g], targets, options, acc);
      });
}

std::vector<TrainingStatistics> CollectGroupTrainingStatistics(
    const Reservoir& reservoir, std::span<const SequenceRef> sequences, int classes, bool bias,
    const PredictionTargets& targets, const LockstepOptions& options,
    const Parallelism& parallelism, std::span<const int> which) {
  for (int g : which) NB_DEMAND(0 <= g && g < kLockstepGroups);
  const TrainingShape shape = CheckTrainingPass(reservoir, sequences, classes, bias, targets);
  const std::vector<std::vector<int>> groups = LockstepGroups(sequences, options.batch_size);
  const int count = static_cast<int>(which.size());
  std::vector<TrainingStatistics> partial;
  partial.reserve(count);
  for (int k = 0; k < count; ++k) partial.push_back(MakeTrainingStatistics(shape, options));
#pragma omp parallel for schedule(dynamic, 1) num_threads(parallelism.num_threads())
  for (int k = 0; k < count; ++k) {
    RunTrainingGroup(reservoir, sequences, groups[which[k]], targets, options, partial[k]);
  }
  return partial;
}

}  // namespace nicobench::esn
