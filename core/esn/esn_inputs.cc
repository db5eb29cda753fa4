#include "core/esn/esn_inputs.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/common/check.h"
#include "core/common/random.h"

namespace nicobench::esn {

void ValidateSomCodebook(const SomCodebook& som, std::string_view name) {
  NB_THROW_UNLESS(som.codebook.rows() > 0 && som.codebook.cols() > 0,
                  name << ": codebook: expected a non-empty [d x K] matrix, got "
                       << som.codebook.rows() << " x " << som.codebook.cols());
  NB_THROW_UNLESS(som.mean.size() == som.codebook.rows() && som.stddev.size() == som.mean.size(),
                  name << ": z-score statistics: expected " << som.codebook.rows()
                       << " means and standard deviations, got " << som.mean.size() << " and "
                       << som.stddev.size());
  NB_THROW_UNLESS((som.stddev.array() > 0.0f).all() && som.stddev.allFinite(),
                  name << ": z-score standard deviation: expected > 0 for every feature");
  NB_THROW_UNLESS(som.codebook.allFinite() && som.mean.allFinite(),
                  name << ": codebook and mean: expected finite values");
}

int FindBmu(const SomCodebook& som, const float* x) {
  const int d = som.dims();
  int best = 0;
  float best_distance = std::numeric_limits<float>::infinity();
  for (int i = 0; i < som.neurons(); ++i) {
    const float* w = som.codebook.data() + static_cast<long>(i) * d;
    float sum = 0.0f;
    for (int k = 0; k < d; ++k) {
      const float diff = w[k] - x[k];
      sum += diff * diff;
    }
    if (sum < best_distance) {  // strict: ties keep the lowest index
      best_distance = sum;
      best = i;
    }
  }
  return best;
}

std::vector<int> SubsampleFrames(int length, int stride) {
  NB_THROW_UNLESS(stride >= 1, "esn.stride: expected >= 1, got " << stride);
  std::vector<int> frames;
  for (int f = 0; f < length; f += stride) frames.push_back(f);
  return frames;
}

DistanceNormaliser FitDistanceNormaliser(std::span<const RawTrialSteps> trials,
                                         std::span<const int> which) {
  NB_DEMAND(!which.empty());
  double sum = 0.0, sum_sq = 0.0;
  std::int64_t count = 0;
  for (int t : which) {
    const VectorXf& d = trials[t].distance;
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      sum += d[i];
      sum_sq += static_cast<double>(d[i]) * d[i];
    }
    count += d.size();
  }
  NB_DEMAND(count > 0);
  const double mean = sum / count;
  const double var = std::max(0.0, sum_sq / count - mean * mean);
  DistanceNormaliser n;
  n.mean = static_cast<float>(mean);
  n.stddev = var > 1e-24 ? static_cast<float>(std::sqrt(var)) : 1.0f;
  return n;
}

InputEncoder::InputEncoder(SomCodebook arm, SomCodebook hand, DistanceNormaliser distance)
    : arm_(std::move(arm)), hand_(std::move(hand)), distance_(distance) {
  ValidateSomCodebook(arm_, "A-SOM");
  ValidateSomCodebook(hand_, "H-SOM");
  NB_THROW_UNLESS(distance_.stddev > 0.0f && std::isfinite(distance_.mean),
                  "distance normaliser: expected a finite mean and stddev > 0");
}

namespace {
int ZScoredBmu(const SomCodebook& som, const float* raw) {
  // d <= a few dozen: a stack buffer keeps the streaming path free of allocations.
  constexpr int kMaxDims = 256;
  NB_DEMAND(som.dims() <= kMaxDims);
  float z[kMaxDims];
  for (int k = 0; k < som.dims(); ++k) z[k] = (raw[k] - som.mean[k]) / som.stddev[k];
  return FindBmu(som, z);
}
}  // namespace

void InputEncoder::FindBmus(const float* arm_raw, const float* hand_raw, int* arm_bmu,
                            int* hand_bmu) const {
  *arm_bmu = ZScoredBmu(arm_, arm_raw);
  *hand_bmu = ZScoredBmu(hand_, hand_raw);
}

void InputEncoder::WriteInput(Context context, int arm_bmu, int hand_bmu, int action,
                              float distance_raw, float contact, float* u) const {
  const int da = arm_.dims();
  const int dh = hand_.dims();
  std::copy_n(arm_.codebook.data() + static_cast<long>(arm_bmu) * da, da, u);
  std::copy_n(hand_.codebook.data() + static_cast<long>(hand_bmu) * dh, dh, u + da);
  int row = da + dh;
  if (UsesAction(context)) {
    NB_DEMAND(action >= 0 && action < kActionCount);
    for (int a = 0; a < kActionCount; ++a) u[row + a] = a == action ? 1.0f : 0.0f;
    row += kActionCount;
  }
  if (UsesDistance(context)) u[row++] = distance_.Apply(distance_raw);
  if (UsesContact(context)) u[row++] = contact;
}

EncodedTrial EncodeTrial(const InputEncoder& encoder, const RawTrialSteps& trial) {
  const int steps = trial.steps();
  NB_THROW_UNLESS(trial.arm.rows() == encoder.arm().dims() && trial.arm.cols() == steps,
                  "trial " << trial.trial_id << ": arm features: expected " << encoder.arm().dims()
                           << " x " << steps << ", got " << trial.arm.rows() << " x "
                           << trial.arm.cols());
  NB_THROW_UNLESS(trial.hand.rows() == encoder.hand().dims() && trial.hand.cols() == steps,
                  "trial " << trial.trial_id << ": hand features: expected "
                           << encoder.hand().dims() << " x " << steps << ", got "
                           << trial.hand.rows() << " x " << trial.hand.cols());
  NB_THROW_UNLESS(
      static_cast<int>(trial.phase.size()) == steps && trial.distance.size() == steps &&
          trial.contact.size() == steps,
      "trial " << trial.trial_id << ": expected " << steps << " phases, distances and contacts");
  NB_THROW_UNLESS(trial.action >= 0 && trial.action < kActionCount,
                  "trial " << trial.trial_id << ": action: expected 0..6, got " << trial.action);
  EncodedTrial out;
  out.trial_id = trial.trial_id;
  out.action = trial.action;
  out.frame = trial.frame;
  out.phase = trial.phase;
  out.distance = trial.distance;
  out.contact = trial.contact;
  out.arm_bmu.resize(steps);
  out.hand_bmu.resize(steps);
  for (int t = 0; t < steps; ++t) {
    NB_THROW_UNLESS(
        trial.phase[t] >= 0 && trial.phase[t] < kPhaseCount,
        "trial " << trial.trial_id << ": phase: expected 0..26, got " << trial.phase[t]);
    encoder.FindBmus(trial.arm.col(t).data(), trial.hand.col(t).data(), &out.arm_bmu[t],
                     &out.hand_bmu[t]);
  }
  return out;
}

MatrixXf BuildInputs(const InputEncoder& encoder, const EncodedTrial& trial, Context context) {
  MatrixXf u(encoder.dims(context), trial.steps());
  for (int t = 0; t < trial.steps(); ++t) {
    encoder.WriteInput(context, trial.arm_bmu[t], trial.hand_bmu[t], trial.action,
                       trial.distance[t], trial.contact[t], u.col(t).data());
  }
  return u;
}

TrialSplit StratifiedSplit(std::span<const int> actions, double train_fraction,
                           std::uint64_t seed) {
  NB_THROW_UNLESS(train_fraction > 0.0 && train_fraction < 1.0,
                  "esn.train_fraction: expected in (0, 1), got " << train_fraction);
  std::vector<std::vector<int>> by_action(kActionCount);
  for (std::size_t i = 0; i < actions.size(); ++i) {
    NB_THROW_UNLESS(actions[i] >= 0 && actions[i] < kActionCount,
                    "trial " << i << ": action: expected 0..6, got " << actions[i]);
    by_action[actions[i]].push_back(static_cast<int>(i));
  }
  Rng rng(seed, Stream::kDatasetSplit);
  TrialSplit split;
  for (std::vector<int>& trials : by_action) {
    rng.Shuffle(trials);
    const std::size_t n_train =
        static_cast<std::size_t>(std::llround(train_fraction * static_cast<double>(trials.size())));
    split.train.insert(split.train.end(), trials.begin(), trials.begin() + n_train);
    split.test.insert(split.test.end(), trials.begin() + n_train, trials.end());
  }
  std::sort(split.train.begin(), split.train.end());
  std::sort(split.test.begin(), split.test.end());
  return split;
}

}  // namespace nicobench::esn
