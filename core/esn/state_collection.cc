#include "core/esn/state_collection.h"

#include <algorithm>
#include <numeric>

#include "core/common/check.h"
#include "core/esn/group_reduction.h"

namespace nicobench::esn {
namespace {

// Adds the post-warm-up steps of one lockstep group to acc, then flushes it.
void AccumulateGroup(const Reservoir& reservoir, std::span<const SequenceRef> sequences,
                     std::span<const int> group, const LockstepOptions& options,
                     RidgeAccumulator& acc) {
  const int stride = reservoir.column_stride();
  const int warmup = options.warmup_steps;
  RunLockstep(reservoir, sequences, group, options.batch_size,
              [&](int t, int active, const float* z, const int* seq) {
                if (t < warmup) return;
                for (int j = 0; j < active; ++j) {
                  acc.Add(z + static_cast<long>(j) * stride, (*sequences[seq[j]].labels)[t]);
                }
              });
  acc.Flush();
}

}  // namespace

void ValidateLockstepSequences(const Reservoir& reservoir, std::span<const SequenceRef> sequences,
                               bool need_labels, int classes) {
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    const SequenceRef& s = sequences[i];
    NB_DEMAND(s.inputs != nullptr || s.columns != nullptr);
    NB_THROW_UNLESS(s.Fits(reservoir.input_dims()), "esn: sequence " << i << ": inputs: expected "
                                                                     << reservoir.input_dims()
                                                                     << " rows, got " << s.rows());
    if (!need_labels) continue;
    NB_THROW_UNLESS(s.labels != nullptr && static_cast<int>(s.labels->size()) == s.steps(),
                    "esn: sequence " << i << ": expected " << s.steps() << " labels");
    for (int label : *s.labels) {
      NB_THROW_UNLESS(label >= 0 && label < classes, "esn: sequence "
                                                         << i << ": label: expected 0.."
                                                         << classes - 1 << ", got " << label);
    }
  }
}

// Sequence indices longest first (ties by index), cut into kLockstepGroups contiguous groups.
std::vector<std::vector<int>> LockstepGroups(std::span<const SequenceRef> sequences,
                                                  int batch_size) {
  NB_THROW_UNLESS(batch_size >= 1, "esn.batch_size: expected >= 1, got " << batch_size);
  std::vector<int> order(sequences.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return sequences[a].steps() > sequences[b].steps(); });
  const int batches = (static_cast<int>(order.size()) + batch_size - 1) / batch_size;
  std::vector<std::vector<int>> groups(kLockstepGroups);
  for (int g = 0; g < kLockstepGroups; ++g) {
    const int first_batch = g * batches / kLockstepGroups;
    const int end_batch = (g + 1) * batches / kLockstepGroups;
    const int begin = std::min<int>(first_batch * batch_size, order.size());
    const int end = std::min<int>(end_batch * batch_size, order.size());
    groups[g].assign(order.begin() + begin, order.begin() + end);
  }
  return groups;
}

void RunLockstep(const Reservoir& reservoir, std::span<const SequenceRef> sequences,
                 std::span<const int> which, int batch_size, const LockstepVisitor& visit) {
  NB_DEMAND(batch_size >= 1);
  const int stride = reservoir.column_stride();
  const int input_row = reservoir.input_row();
  const int dims = reservoir.input_dims();
  const int capacity = std::max(1, std::min(batch_size, static_cast<int>(which.size())));
  MatrixXf z(stride, capacity);
  VectorXf pre(reservoir.workspace_floats(capacity));
  std::vector<int> members;
  for (std::size_t begin = 0; begin < which.size(); begin += batch_size) {
    const std::size_t end = std::min(which.size(), begin + batch_size);
    members.assign(which.begin() + begin, which.begin() + end);
    for (int m : members) NB_DEMAND(sequences[m].rows() == dims);  // held here
    // Longest first inside the batch: the running trials are always a prefix.
    std::stable_sort(members.begin(), members.end(),
                     [&](int a, int b) { return sequences[a].steps() > sequences[b].steps(); });
    const int size = static_cast<int>(members.size());
    reservoir.ResetColumns(z.data(), size);
    int active = size;
    for (int t = 0;; ++t) {
      while (active > 0 && sequences[members[active - 1]].steps() <= t) --active;
      if (active == 0) break;
      for (int j = 0; j < active; ++j) {
        sequences[members[j]].Write(t, z.data() + static_cast<long>(j) * stride + input_row);
      }
      reservoir.AdvanceColumns(z.data(), active, pre.data());
      visit(t, active, z.data(), members.data());
    }
  }
}

std::vector<RidgeAccumulator> CollectGroupRidgeStatistics(const Reservoir& reservoir,
                                                          std::span<const SequenceRef> sequences,
                                                          int classes, bool bias,
                                                          const LockstepOptions& options,
                                                          const Parallelism& parallelism,
                                                          std::span<const int> which) {
  for (int g : which) NB_DEMAND(0 <= g && g < kLockstepGroups);
  ValidateLockstepSequences(reservoir, sequences, /*need_labels=*/true, classes);
  const std::vector<std::vector<int>> groups = LockstepGroups(sequences, options.batch_size);
  const int count = static_cast<int>(which.size());
  std::vector<RidgeAccumulator> partial;
  partial.reserve(count);
  for (int g = 0; g < count; ++g) {
    partial.emplace_back(reservoir.units(), classes, bias, /*block=*/256, options.xtx_precision);
  }
#pragma omp parallel for schedule(dynamic, 1) num_threads(parallelism.num_threads())
  for (int g = 0; g < count; ++g) {
    AccumulateGroup(reservoir, sequences, groups[which[g]], options, partial[g]);
  }
  return partial;
}

RidgeAccumulator CollectRidgeStatistics(const Reservoir& reservoir,
                                        std::span<const SequenceRef> sequences, int classes,
                                        bool bias, const LockstepOptions& options,
                                        const Parallelism& parallelism) {
  ValidateLockstepSequences(reservoir, sequences, /*need_labels=*/true, classes);
  const std::vector<std::vector<int>> groups = LockstepGroups(sequences, options.batch_size);
  auto make = [&] {
    return RidgeAccumulator(reservoir.units(), classes, bias, /*block=*/256, options.xtx_precision);
  };
  auto run_group = [&](int g, RidgeAccumulator& acc) {
    AccumulateGroup(reservoir, sequences, groups[g], options, acc);
  };
  // Merged in group order: identical sums for any thread count.
  return ReduceGroupsInOrder<RidgeAccumulator>(kLockstepGroups, parallelism, make, run_group);
}

std::vector<std::vector<int>> PredictLockstep(const Reservoir& reservoir,
                                              const RidgeReadout& readout,
                                              std::span<const SequenceRef> sequences,
                                              const LockstepOptions& options,
                                              const Parallelism& parallelism) {
  return PredictLockstep(reservoir, readout, sequences, options, parallelism, AllLockstepGroups());
}

std::vector<int> AllLockstepGroups() {
  std::vector<int> all(kLockstepGroups);
  std::iota(all.begin(), all.end(), 0);
  return all;
}

std::vector<std::vector<int>> PredictLockstep(const Reservoir& reservoir,
                                              const RidgeReadout& readout,
                                              std::span<const SequenceRef> sequences,
                                              const LockstepOptions& options,
                                              const Parallelism& parallelism,
                                              std::span<const int> which) {
  for (int g : which) NB_DEMAND(0 <= g && g < kLockstepGroups);
  ValidateLockstepSequences(reservoir, sequences, /*need_labels=*/false, 0);
  NB_THROW_UNLESS(readout.units() == reservoir.units(), "esn: readout has " << readout.units()
                                                                            << " units, reservoir "
                                                                            << reservoir.units());
  const int warmup = options.warmup_steps;
  std::vector<std::vector<int>> result(sequences.size());
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    result[i].assign(std::max(0, sequences[i].steps() - warmup), -1);
  }
  const std::vector<std::vector<int>> groups = LockstepGroups(sequences, options.batch_size);
  const int stride = reservoir.column_stride();
  const int count = static_cast<int>(which.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(parallelism.num_threads())
  for (int k = 0; k < count; ++k) {
    MatrixXf scores(readout.padded_classes(), options.batch_size);
    std::vector<int> labels(options.batch_size);
    RunLockstep(reservoir, sequences, groups[which[k]], options.batch_size,
                [&](int t, int active, const float* z, const int* seq) {
                  if (t < warmup) return;
                  readout.Predict(z, stride, active, scores.data(), labels.data());
                  for (int j = 0; j < active; ++j) result[seq[j]][t - warmup] = labels[j];
                });
  }
  return result;
}

std::vector<MatrixXf> CollectStates(const Reservoir& reservoir,
                                    std::span<const SequenceRef> sequences,
                                    const LockstepOptions& options,
                                    const Parallelism& parallelism) {
  ValidateLockstepSequences(reservoir, sequences, /*need_labels=*/false, 0);
  std::vector<MatrixXf> result(sequences.size());
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    result[i].resize(reservoir.units(), sequences[i].steps());
  }
  const std::vector<std::vector<int>> groups = LockstepGroups(sequences, options.batch_size);
  const int stride = reservoir.column_stride();
  const int n = reservoir.units();
#pragma omp parallel for schedule(dynamic, 1) num_threads(parallelism.num_threads())
  for (int g = 0; g < kLockstepGroups; ++g) {
    RunLockstep(reservoir, sequences, groups[g], options.batch_size,
                [&](int t, int active, const float* z, const int* seq) {
                  for (int j = 0; j < active; ++j) {
                    std::copy_n(z + static_cast<long>(j) * stride, n, result[seq[j]].col(t).data());
                  }
                });
  }
  return result;
}

MatrixXf StatesStepByStep(const Reservoir& reservoir, ConstRef<MatrixXf> inputs) {
  ReservoirState state(reservoir);
  MatrixXf states(reservoir.units(), inputs.cols());
  for (Eigen::Index t = 0; t < inputs.cols(); ++t) {
    state.Step(inputs.col(t));
    states.col(t) = state.x();
  }
  return states;
}

std::int64_t CountScoredSteps(std::span<const SequenceRef> sequences, int warmup_steps) {
  std::int64_t total = 0;
  for (const SequenceRef& s : sequences) total += std::max(0, s.steps() - warmup_steps);
  return total;
}

}  // namespace nicobench::esn
