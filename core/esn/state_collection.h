// Teacher-forced state collection with many trials advanced in lockstep.
//
// Trials are sorted by length (longest first, ties by index) and cut into batches of
// `batch_size`; a batch keeps one state column per trial ([column_stride x B], see
// reservoir.h), so a step is one matrix-matrix product. Inside a batch the trials are
// ordered longest first, so the trials still running are always a prefix of the columns:
// a trial that ended simply drops out of the product (no padding steps, no masking).
// Each trial starts from the zero state; the first `warmup_steps` steps of every trial
// are run but neither collected nor scored.
//
// Parallelism: the batches are split into kLockstepGroups fixed, contiguous groups; OpenMP
// threads take whole groups, each group has its own accumulator, and the accumulators are
// merged in group order. With the fixed-order product of the reservoir, states, X^T X and
// predictions are bit-identical for any thread count.
#pragma once

#include <algorithm>
#include <functional>
#include <span>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/esn/input_columns.h"
#include "core/esn/reservoir.h"
#include "core/esn/ridge_readout.h"

namespace nicobench::esn {

inline constexpr int kLockstepGroups = 8;

struct LockstepOptions {
  int warmup_steps = 5;  // steps per trial excluded from training and scoring
  int batch_size = 64;   // trials advanced together
  // How the training pass sums X^T X (ridge_readout.h); kDouble is the earlier all-double path.
  XtxPrecision xtx_precision = XtxPrecision::kMixed;
};

// A trial's inputs [D x steps], stored (`inputs`) or computed where read (`columns`, when
// `inputs` is null), and (for training and scoring) its labels [steps]. Stored inputs with
// no rows (0 x steps, no data) stand for a trial another process holds: it counts in the
// lockstep groups with its length, and only the groups that hold none of them may be run.
struct SequenceRef {
  const MatrixXf* inputs = nullptr;
  const std::vector<int>* labels = nullptr;  // may be null for prediction only
  const InputColumns* columns = nullptr;

  int steps() const {
    return static_cast<int>(inputs != nullptr ? inputs->cols() : columns->steps());
  }
  int rows() const {
    return static_cast<int>(inputs != nullptr ? inputs->rows() : columns->rows());
  }
  // Inputs of `dims` rows, or a stored placeholder (no rows).
  bool Fits(int dims) const {
    return (inputs != nullptr || columns != nullptr) &&
           (rows() == dims || (inputs != nullptr && rows() == 0));
  }
  // u(t) [rows()] into `u`. @pre 0 <= t < steps(), rows() > 0.
  void Write(int t, float* u) const {
    if (inputs != nullptr) {
      std::copy_n(inputs->col(t).data(), inputs->rows(), u);
    } else {
      columns->Write(t, u);
    }
  }
};

// Called after every lockstep step t with the `active` state columns (z, leading dimension
// reservoir.column_stride()) and, per column, the index into the sequence list.
using LockstepVisitor =
    std::function<void(int step, int active, const float* z, const int* sequence_of_column)>;

// The inputs of every sequence have reservoir.input_dims() rows (or none, see SequenceRef)
// and, with need_labels, one
// label per step in [0, classes). @throws InputError naming the sequence otherwise.
void ValidateLockstepSequences(const Reservoir& reservoir, std::span<const SequenceRef> sequences,
                               bool need_labels, int classes);

// Sequence indices longest first (ties by index), cut into kLockstepGroups contiguous
// groups of whole batches: the unit of parallel work, merged in group order.
// @throws InputError if batch_size < 1.
std::vector<std::vector<int>> LockstepGroups(std::span<const SequenceRef> sequences,
                                             int batch_size);

// Runs the listed sequences (indices into `sequences`) batch by batch in the caller's
// thread. Used by the functions below; exposed for tests and benchmarks.
// @pre every inputs matrix has reservoir.input_dims() rows.
void RunLockstep(const Reservoir& reservoir, std::span<const SequenceRef> sequences,
                 std::span<const int> which, int batch_size, const LockstepVisitor& visit);

// The training pass: X^T X and X^T Y over all post-warm-up steps of all sequences.
// @throws InputError on mismatched dimensions or labels out of range.
RidgeAccumulator CollectRidgeStatistics(const Reservoir& reservoir,
                                        std::span<const SequenceRef> sequences, int classes,
                                        bool bias, const LockstepOptions& options,
                                        const Parallelism& parallelism);

// The training pass of the listed groups of LockstepGroups only (indices in [0,
// kLockstepGroups)): one flushed accumulator per listed group, in list order.
// CollectRidgeStatistics is their merge over all kLockstepGroups groups in group order, so
// a data-parallel run that holds whole groups and merges everyone's in group order gets
// the same bits. @throws InputError as CollectRidgeStatistics.
std::vector<RidgeAccumulator> CollectGroupRidgeStatistics(const Reservoir& reservoir,
                                                          std::span<const SequenceRef> sequences,
                                                          int classes, bool bias,
                                                          const LockstepOptions& options,
                                                          const Parallelism& parallelism,
                                                          std::span<const int> groups);

// Online predictions (Eq. 5) of every post-warm-up step: result[i][t - warmup].
std::vector<std::vector<int>> PredictLockstep(const Reservoir& reservoir,
                                              const RidgeReadout& readout,
                                              std::span<const SequenceRef> sequences,
                                              const LockstepOptions& options,
                                              const Parallelism& parallelism);
// The same for the sequences of the listed groups only (the others' entries are left at
// -1): each sequence's predictions do not depend on which groups run.
std::vector<std::vector<int>> PredictLockstep(const Reservoir& reservoir,
                                              const RidgeReadout& readout,
                                              std::span<const SequenceRef> sequences,
                                              const LockstepOptions& options,
                                              const Parallelism& parallelism,
                                              std::span<const int> groups);

// 0, 1, ..., kLockstepGroups - 1.
std::vector<int> AllLockstepGroups();

// Every state x(t) of every sequence: result[i] is [N x steps] (warm-up included).
std::vector<MatrixXf> CollectStates(const Reservoir& reservoir,
                                    std::span<const SequenceRef> sequences,
                                    const LockstepOptions& options, const Parallelism& parallelism);

// The reference: one trial stepped alone with ReservoirState. [N x steps].
MatrixXf StatesStepByStep(const Reservoir& reservoir, ConstRef<MatrixXf> inputs);

// Post-warm-up steps over the sequences: sum of max(0, steps - warmup).
std::int64_t CountScoredSteps(std::span<const SequenceRef> sequences, int warmup_steps);

}  // namespace nicobench::esn
