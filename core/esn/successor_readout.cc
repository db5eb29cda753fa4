#include "core/esn/successor_readout.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "core/common/check.h"
#include "core/esn/group_reduction.h"

namespace nicobench::esn {

SuccessorStatistics::SuccessorStatistics(int state_features, int neurons, int horizon)
    : state_features_(state_features),
      neurons_(neurons),
      horizon_(horizon),
      gram_(state_features, /*classes=*/1, /*bias=*/true, /*block=*/256, XtxPrecision::kMixed),
      by_current_(MatrixXd::Zero(state_features + 1, neurons)),
      by_next_(MatrixXd::Zero(state_features + 1, static_cast<Eigen::Index>(horizon) * neurons)),
      current_counts_(VectorXd::Zero(neurons)),
      sample_(state_features + 1) {
  NB_DEMAND(state_features >= 1 && neurons >= 1 && horizon >= 1);
}

void SuccessorStatistics::Add(const float* s, int current, const int* next) {
  gram_.Add(s, 0);
  for (int i = 0; i < state_features_; ++i) sample_[i] = s[i];
  sample_[state_features_] = 1.0;
  by_current_.col(current) += sample_;
  current_counts_[current] += 1.0;
  const std::int64_t outputs = static_cast<std::int64_t>(horizon_) * neurons_;
  for (int h = 0; h < horizon_; ++h) {
    const std::int64_t column = static_cast<std::int64_t>(h) * neurons_ + next[h];
    by_next_.col(column) += sample_;
    transitions_.push_back(current * outputs + column);
  }
}

void SuccessorStatistics::Merge(SuccessorStatistics& other) {
  NB_DEMAND(other.state_features_ == state_features_ && other.neurons_ == neurons_ &&
            other.horizon_ == horizon_);
  gram_.Merge(other.gram_);
  by_current_ += other.by_current_;
  by_next_ += other.by_next_;
  current_counts_ += other.current_counts_;
  transitions_.insert(transitions_.end(), other.transitions_.begin(), other.transitions_.end());
}

void SuccessorStatistics::Reset() {
  gram_.Reset();
  by_current_.setZero();
  by_next_.setZero();
  current_counts_.setZero();
  transitions_.clear();
}

SuccessorStatistics::Solution SuccessorStatistics::Solve(int units, double lambda) {
  NB_THROW_UNLESS(lambda >= 0.0, "successor readout: lambda: expected >= 0, got " << lambda);
  gram_.Flush();
  NB_THROW_UNLESS(gram_.samples() > 0, "successor readout: no training samples");
  const int features = state_features_ + 1;
  const Eigen::Index outputs = by_next_.cols();
  MatrixXd system = gram_.xtx_lower().selfadjointView<Eigen::Lower>();
  system.diagonal().array() += lambda;
  // D^-1; a neuron never current (count 0, lambda 0) has no e weights at all.
  VectorXd d_inverse(neurons_);
  for (int k = 0; k < neurons_; ++k) {
    const double d = current_counts_[k] + lambda;
    d_inverse[k] = d > 0.0 ? 1.0 / d : 0.0;
  }
  const MatrixXd scaled = by_current_ * d_inverse.asDiagonal();  // B D^-1
  system.noalias() -= scaled * by_current_.transpose();
  MatrixXd rhs = by_next_;
  // T, counted from the sorted keys, as (current, column, count).
  std::sort(transitions_.begin(), transitions_.end());
  struct Count {
    int current;
    Eigen::Index column;
    double count;
  };
  std::vector<Count> counts;
  for (std::size_t i = 0; i < transitions_.size();) {
    std::size_t j = i;
    while (j < transitions_.size() && transitions_[j] == transitions_[i]) ++j;
    counts.push_back({static_cast<int>(transitions_[i] / outputs), transitions_[i] % outputs,
                      static_cast<double>(j - i)});
    i = j;
  }
  for (const Count& c : counts) rhs.col(c.column) -= c.count * scaled.col(c.current);
  MatrixXd w_state;
  const Eigen::LLT<MatrixXd> llt(system);
  if (llt.info() == Eigen::Success) {
    w_state = llt.solve(rhs);
  } else {
    w_state = system.ldlt().solve(rhs);
  }
  MatrixXd w_current = -(by_current_.transpose() * w_state);  // -B^T W_s
  for (const Count& c : counts) w_current(c.current, c.column) += c.count;
  w_current = d_inverse.asDiagonal() * w_current;
  NB_DEMAND(w_state.rows() == features);
  return Solution{RidgeReadout(units, state_features_ - units, /*bias=*/true, std::move(w_state)),
                  w_current.transpose().cast<float>()};
}

SuccessorReadout::SuccessorReadout(SuccessorStatistics::Solution arm,
                                   SuccessorStatistics::Solution hand, int horizon)
    : arm_(std::move(arm)), hand_(std::move(hand)), horizon_(horizon) {
  NB_DEMAND(arm_.state.classes() == horizon * arm_.current.cols() &&
            hand_.state.classes() == horizon * hand_.current.cols());
}

void SuccessorReadout::PredictMap(const SuccessorStatistics::Solution& map, int horizon,
                                  const float* z, int ldz, int n, const int* now, int* out,
                                  std::vector<float>& scores) {
  const int rows = map.state.padded_classes();
  const int neurons = static_cast<int>(map.current.cols());
  scores.resize(static_cast<std::size_t>(rows) * n);
  map.state.Outputs(z, ldz, n, scores.data());
  for (int j = 0; j < n; ++j) {
    const float* s = scores.data() + static_cast<std::size_t>(j) * rows;
    const float* e = map.current.col(now[j]).data();
    for (int h = 0; h < horizon; ++h) {
      const Eigen::Index first = static_cast<Eigen::Index>(h) * neurons;
      int best = 0;
      float best_score = s[first] + e[first];
      for (int k = 1; k < neurons; ++k) {
        const float score = s[first + k] + e[first + k];
        if (score > best_score) {
          best = k;
          best_score = score;
        }
      }
      out[j * horizon + h] = best;
    }
  }
}

void SuccessorReadout::Predict(const float* z, int ldz, int n, const int* arm_now,
                               const int* hand_now, int* arm, int* hand) const {
  thread_local std::vector<float> scores;
  PredictMap(arm_, horizon_, z, ldz, n, arm_now, arm, scores);
  PredictMap(hand_, horizon_, z, ldz, n, hand_now, hand, scores);
}

namespace {

std::vector<SequenceRef> CheckedSequences(const Reservoir& reservoir,
                                          std::span<const SuccessorTrial> trials, int arm_neurons,
                                          int hand_neurons, int horizon) {
  NB_THROW_UNLESS(horizon >= 1, "successor readout: horizon: expected >= 1, got " << horizon);
  std::vector<SequenceRef> sequences;
  sequences.reserve(trials.size());
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const SuccessorTrial& trial = trials[i];
    NB_THROW_UNLESS(trial.arm_bmu != nullptr && trial.hand_bmu != nullptr &&
                        static_cast<int>(trial.arm_bmu->size()) == trial.inputs.steps() &&
                        static_cast<int>(trial.hand_bmu->size()) == trial.inputs.steps(),
                    "successor readout: trial " << i << ": expected one BMU of each map per step");
    for (int b : *trial.arm_bmu) {
      NB_THROW_UNLESS(0 <= b && b < arm_neurons, "successor readout: trial " << i << ": arm BMU "
                                                                             << b << " outside 0.."
                                                                             << arm_neurons - 1);
    }
    for (int b : *trial.hand_bmu) {
      NB_THROW_UNLESS(0 <= b && b < hand_neurons, "successor readout: trial " << i << ": hand BMU "
                                                                              << b << " outside 0.."
                                                                              << hand_neurons - 1);
    }
    sequences.push_back(SequenceRef{trial.inputs.inputs, nullptr, trial.inputs.columns});
  }
  ValidateLockstepSequences(reservoir, sequences, /*need_labels=*/false, 0);
  return sequences;
}

struct BothMaps {
  SuccessorStatistics arm, hand;
  void Merge(BothMaps& other) {
    arm.Merge(other.arm);
    hand.Merge(other.hand);
  }
  void Reset() {
    arm.Reset();
    hand.Reset();
  }
};

}  // namespace

SuccessorReadout TrainSuccessorReadout(const Reservoir& reservoir,
                                       std::span<const SuccessorTrial> trials, int arm_neurons,
                                       int hand_neurons, int horizon, double lambda,
                                       const LockstepOptions& options,
                                       const Parallelism& parallelism, bool state) {
  const std::vector<SequenceRef> sequences =
      CheckedSequences(reservoir, trials, arm_neurons, hand_neurons, horizon);
  const std::vector<std::vector<int>> groups = LockstepGroups(sequences, options.batch_size);
  const int units = reservoir.units();
  const int inputs = reservoir.input_dims();
  const int stride = reservoir.column_stride();
  const int input_row = reservoir.input_row();
  BothMaps sums = ReduceGroupsInOrder<BothMaps>(
      kLockstepGroups, parallelism,
      [&] {
        return BothMaps{SuccessorStatistics(units + inputs, arm_neurons, horizon),
                        SuccessorStatistics(units + inputs, hand_neurons, horizon)};
      },
      [&](int g, BothMaps& acc) {
        std::vector<float> s(units + inputs, 0.0f);
        std::vector<int> arm_next(horizon), hand_next(horizon);
        RunLockstep(reservoir, sequences, groups[g], options.batch_size,
                    [&](int t, int active, const float* z, const int* seq) {
                      if (t < options.warmup_steps) return;
                      for (int j = 0; j < active; ++j) {
                        const SuccessorTrial& trial = trials[seq[j]];
                        if (t + horizon >= trial.inputs.steps()) continue;
                        const float* column = z + static_cast<long>(j) * stride;
                        if (state) {
                          std::copy_n(column, units, s.data());
                          std::copy_n(column + input_row, inputs, s.data() + units);
                        }
                        for (int h = 0; h < horizon; ++h) {
                          arm_next[h] = (*trial.arm_bmu)[t + h + 1];
                          hand_next[h] = (*trial.hand_bmu)[t + h + 1];
                        }
                        acc.arm.Add(s.data(), (*trial.arm_bmu)[t], arm_next.data());
                        acc.hand.Add(s.data(), (*trial.hand_bmu)[t], hand_next.data());
                      }
                    });
      });
  return SuccessorReadout(sums.arm.Solve(units, lambda), sums.hand.Solve(units, lambda), horizon);
}

std::vector<SuccessorHorizon> EvaluateSuccessorReadout(
    const Reservoir& reservoir, const SuccessorReadout& readout,
    std::span<const SuccessorTrial> trials, const MarkovChain& arm_chain,
    const MarkovChain& hand_chain, const LockstepOptions& options, const Parallelism& parallelism) {
  const int horizon = readout.horizon();
  NB_THROW_UNLESS(arm_chain.max_horizon() >= horizon && hand_chain.max_horizon() >= horizon &&
                      arm_chain.states() == readout.arm_neurons() &&
                      hand_chain.states() == readout.hand_neurons(),
                  "successor readout: the Markov chains do not cover the maps and the horizon");
  const std::vector<SequenceRef> sequences =
      CheckedSequences(reservoir, trials, readout.arm_neurons(), readout.hand_neurons(), horizon);
  const std::vector<std::vector<int>> groups = LockstepGroups(sequences, options.batch_size);
  // Integer counts per group and horizon: [model arm, model hand, markov arm, markov hand,
  // persistence arm, persistence hand, samples], summed in any order.
  constexpr int kCounts = 7;
  std::vector<std::int64_t> counts(static_cast<std::size_t>(kLockstepGroups) * horizon * kCounts);
  const int stride = reservoir.column_stride();
#pragma omp parallel for schedule(dynamic, 1) num_threads(parallelism.num_threads())
  for (int g = 0; g < kLockstepGroups; ++g) {
    std::int64_t* mine = counts.data() + static_cast<std::size_t>(g) * horizon * kCounts;
    std::vector<int> arm_now, hand_now, arm, hand;
    RunLockstep(reservoir, sequences, groups[g], options.batch_size,
                [&](int t, int active, const float* z, const int* seq) {
                  if (t < options.warmup_steps) return;
                  arm_now.resize(active);
                  hand_now.resize(active);
                  arm.resize(static_cast<std::size_t>(active) * horizon);
                  hand.resize(arm.size());
                  for (int j = 0; j < active; ++j) {
                    arm_now[j] = (*trials[seq[j]].arm_bmu)[t];
                    hand_now[j] = (*trials[seq[j]].hand_bmu)[t];
                  }
                  readout.Predict(z, stride, active, arm_now.data(), hand_now.data(), arm.data(),
                                  hand.data());
                  for (int j = 0; j < active; ++j) {
                    const SuccessorTrial& trial = trials[seq[j]];
                    for (int h = 1; h <= horizon && t + h < trial.inputs.steps(); ++h) {
                      const int true_arm = (*trial.arm_bmu)[t + h];
                      const int true_hand = (*trial.hand_bmu)[t + h];
                      std::int64_t* c = mine + static_cast<std::size_t>(h - 1) * kCounts;
                      c[0] += arm[j * horizon + h - 1] == true_arm;
                      c[1] += hand[j * horizon + h - 1] == true_hand;
                      c[2] += arm_chain.Predict(arm_now[j], h) == true_arm;
                      c[3] += hand_chain.Predict(hand_now[j], h) == true_hand;
                      c[4] += arm_now[j] == true_arm;
                      c[5] += hand_now[j] == true_hand;
                      c[6] += 1;
                    }
                  }
                });
  }
  std::vector<SuccessorHorizon> result(horizon);
  for (int h = 0; h < horizon; ++h) {
    std::int64_t total[kCounts] = {};
    for (int g = 0; g < kLockstepGroups; ++g) {
      for (int k = 0; k < kCounts; ++k) {
        total[k] += counts[(static_cast<std::size_t>(g) * horizon + h) * kCounts + k];
      }
    }
    const double n = static_cast<double>(std::max<std::int64_t>(1, total[6]));
    result[h] = SuccessorHorizon{h + 1,        total[6],     total[0] / n, total[1] / n,
                                 total[2] / n, total[3] / n, total[4] / n, total[5] / n};
  }
  return result;
}

}  // namespace nicobench::esn
