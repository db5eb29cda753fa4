#include "core/esn/esn_inputs.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/common/check.h"
#include "core/common/isa.h"
#include "core/common/random.h"
#include "core/esn/simd_kernels.h"
#include "core/esn/squared_distance.h"

namespace nicobench::esn {

std::string_view MapSetName(MapSet maps) {
  switch (maps) {
    case MapSet::kBoth:
      return "both";
    case MapSet::kArm:
      return "arm";
    case MapSet::kHand:
      return "hand";
    case MapSet::kCombined:
      return "combined";
  }
  return "?";
}

std::string_view SomInputName(SomInput input) {
  switch (input) {
    case SomInput::kBmuWeights:
      return "bmu_weights";
    case SomInput::kRawFeatures:
      return "raw_features";
    case SomInput::kBmuOneHot:
      return "bmu_one_hot";
  }
  return "?";
}

MapSet ParseMapSet(std::string_view name, std::string_view where) {
  for (MapSet m : {MapSet::kBoth, MapSet::kArm, MapSet::kHand, MapSet::kCombined}) {
    if (MapSetName(m) == name) return m;
  }
  NB_THROW_UNLESS(false,
                  where << ": expected one of both, arm, hand, combined, got '" << name << "'");
  return MapSet::kBoth;
}

SomInput ParseSomInput(std::string_view name, std::string_view where) {
  for (SomInput i : {SomInput::kBmuWeights, SomInput::kRawFeatures, SomInput::kBmuOneHot}) {
    if (SomInputName(i) == name) return i;
  }
  NB_THROW_UNLESS(false, where << ": expected one of bmu_weights, raw_features, bmu_one_hot, got '"
                               << name << "'");
  return SomInput::kBmuWeights;
}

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

namespace {

float SquaredDistance(const SomCodebook& som, int neuron, const float* x) {
  const int d = som.dims();
  return esn::SquaredDistance(som.codebook.data() + static_cast<long>(neuron) * d, 1, d, x);
}

}  // namespace

int FindBmuAmong(const SomCodebook& som, std::span<const int> among, int also, const float* x) {
  int best = -1;
  float best_distance = std::numeric_limits<float>::infinity();
  auto consider = [&](int i) {
    const float sum = SquaredDistance(som, i, x);
    if (best < 0 || sum < best_distance || (sum == best_distance && i < best)) {
      best_distance = sum;
      best = i;
    }
  };
  for (int i : among) consider(i);
  if (also >= 0) consider(also);
  return best;
}

int FindBmu(const SomCodebook& som, const float* x) {
  int best = 0;
  float best_distance = std::numeric_limits<float>::infinity();
  for (int i = 0; i < som.neurons(); ++i) {
    const float sum = SquaredDistance(som, i, x);
    if (sum < best_distance) {  // strict: ties keep the lowest index
      best_distance = sum;
      best = i;
    }
  }
  return best;
}

int FindBmuTransposed(const float* wt, int neurons, int dims, const float* x, int guess) {
  NB_DEMAND(guess < neurons);
  // The many-query kernel on this one query; its guess only bounds the search (neuron 0
  // when there is none).
  const int bound_by = guess >= 0 ? guess : 0;
  int nearest = 0;
  bool decided = false;
#if defined(NICOBENCH_HAVE_V4_KERNELS)
  if (ActiveIsa() == Isa::kV4) {
    v4::NearestNeuronsMany(wt, neurons, dims, x, dims, 1, &bound_by, &nearest, &decided);
  } else
#endif
  {
#if defined(__AVX2__) && defined(__FMA__)
    v3::NearestNeuronsMany(wt, neurons, dims, x, dims, 1, &bound_by, &nearest, &decided);
#endif
  }
  if (decided) return nearest;
  // A minimum that is not finite (NaN or +inf distances): FindBmu's rule, neuron by neuron.
  int best = 0;
  float best_distance = std::numeric_limits<float>::infinity();
  for (int i = 0; i < neurons; ++i) {
    const float sum = SquaredDistance(wt + i, neurons, dims, x);
    if (sum < best_distance) {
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
    : InputEncoder(std::move(arm), std::move(hand), distance, InputVariant{}) {}

InputEncoder::InputEncoder(SomCodebook arm, SomCodebook hand, DistanceNormaliser distance,
                           InputVariant variant, SomCodebook combined)
    : arm_(std::move(arm)),
      hand_(std::move(hand)),
      distance_(distance),
      variant_(variant),
      combined_(std::move(combined)) {
  ValidateSomCodebook(arm_, "A-SOM");
  ValidateSomCodebook(hand_, "H-SOM");
  arm_t_ = arm_.codebook.transpose();
  hand_t_ = hand_.codebook.transpose();
  NB_THROW_UNLESS(distance_.stddev > 0.0f && std::isfinite(distance_.mean),
                  "distance normaliser: expected a finite mean and stddev > 0");
  if (variant_.maps == MapSet::kCombined) {
    ValidateSomCodebook(combined_, "combined SOM");
    NB_THROW_UNLESS(combined_.dims() == arm_.dims() + hand_.dims(),
                    "combined SOM: expected " << arm_.dims() + hand_.dims()
                                              << " features (arm + hand), got "
                                              << combined_.dims());
  }
}

int InputEncoder::bmu_dims() const {
  const bool one_hot = variant_.som_input == SomInput::kBmuOneHot;
  const int arm = one_hot ? arm_.neurons() : arm_.dims();
  const int hand = one_hot ? hand_.neurons() : hand_.dims();
  switch (variant_.maps) {
    case MapSet::kArm:
      return arm;
    case MapSet::kHand:
      return hand;
    case MapSet::kCombined:
      return one_hot ? combined_.neurons() : arm_.dims() + hand_.dims();
    case MapSet::kBoth:
      break;
  }
  return arm + hand;
}

namespace {
int ZScoredBmu(const SomCodebook& som, const MatrixXf& transposed, const float* raw, int guess) {
  // d <= a few dozen: a stack buffer keeps the streaming path free of allocations.
  constexpr int kMaxDims = 256;
  NB_DEMAND(som.dims() <= kMaxDims);
  float z[kMaxDims];
  for (int k = 0; k < som.dims(); ++k) z[k] = (raw[k] - som.mean[k]) / som.stddev[k];
  return FindBmuTransposed(transposed.data(), som.neurons(), som.dims(), z, guess);
}
}  // namespace

void InputEncoder::FindBmus(const float* arm_raw, const float* hand_raw, int* arm_bmu,
                            int* hand_bmu, int arm_guess, int hand_guess) const {
  *arm_bmu = ZScoredBmu(arm_, arm_t_, arm_raw, arm_guess);
  *hand_bmu = ZScoredBmu(hand_, hand_t_, hand_raw, hand_guess);
}

void InputEncoder::WriteInput(Context context, int arm_bmu, int hand_bmu, int action,
                              float distance_raw, float contact, float* u) const {
  NB_DEMAND(variant_.IsDefault());
  const int da = arm_.dims();
  const int dh = hand_.dims();
  std::copy_n(arm_.codebook.data() + static_cast<long>(arm_bmu) * da, da, u);
  std::copy_n(hand_.codebook.data() + static_cast<long>(hand_bmu) * dh, dh, u + da);
  WriteContext(context, action, distance_raw, contact, u + da + dh);
}

void InputEncoder::WriteContext(Context context, int action, float distance_raw, float contact,
                                float* u) const {
  int row = 0;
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
    // The previous step's BMUs bound the searches (consecutive steps are mostly near).
    encoder.FindBmus(trial.arm.col(t).data(), trial.hand.col(t).data(), &out.arm_bmu[t],
                     &out.hand_bmu[t], t > 0 ? out.arm_bmu[t - 1] : -1,
                     t > 0 ? out.hand_bmu[t - 1] : -1);
  }
  const InputVariant& variant = encoder.variant();
  const int da = encoder.arm().dims(), dh = encoder.hand().dims();
  if (variant.som_input == SomInput::kRawFeatures) out.z_features.resize(da + dh, steps);
  for (int t = 0; t < out.z_features.cols(); ++t) {
    for (int k = 0; k < da; ++k) {
      out.z_features(k, t) = (trial.arm(k, t) - encoder.arm().mean[k]) / encoder.arm().stddev[k];
    }
    for (int k = 0; k < dh; ++k) {
      out.z_features(da + k, t) =
          (trial.hand(k, t) - encoder.hand().mean[k]) / encoder.hand().stddev[k];
    }
  }
  if (variant.maps == MapSet::kCombined && variant.som_input != SomInput::kRawFeatures) {
    // The combined map's own statistics, over the concatenated raw features.
    const SomCodebook& c = encoder.combined();
    VectorXf z(da + dh);
    out.combined_bmu.resize(steps);
    for (int t = 0; t < steps; ++t) {
      for (int k = 0; k < da + dh; ++k) {
        const float raw = k < da ? trial.arm(k, t) : trial.hand(k - da, t);
        z[k] = (raw - c.mean[k]) / c.stddev[k];
      }
      out.combined_bmu[t] = FindBmu(c, z.data());
    }
  }
  return out;
}

namespace {

// The SOM part of one step's u(t) [encoder.bmu_dims()] for any InputVariant.
void WriteSomPart(const InputEncoder& encoder, const EncodedTrial& trial, int t, float* u) {
  const InputVariant& v = encoder.variant();
  const bool arm = v.maps == MapSet::kBoth || v.maps == MapSet::kArm;
  const bool hand = v.maps == MapSet::kBoth || v.maps == MapSet::kHand;
  const int da = encoder.arm().dims(), dh = encoder.hand().dims();
  int row = 0;
  auto weights = [&](const SomCodebook& som, int bmu) {
    std::copy_n(som.codebook.data() + static_cast<long>(bmu) * som.dims(), som.dims(), u + row);
    row += som.dims();
  };
  auto one_hot = [&](const SomCodebook& som, int bmu) {
    std::fill_n(u + row, som.neurons(), 0.0f);
    u[row + bmu] = 1.0f;
    row += som.neurons();
  };
  switch (v.som_input) {
    case SomInput::kBmuWeights:
      if (v.maps == MapSet::kCombined) weights(encoder.combined(), trial.combined_bmu[t]);
      if (arm) weights(encoder.arm(), trial.arm_bmu[t]);
      if (hand) weights(encoder.hand(), trial.hand_bmu[t]);
      break;
    case SomInput::kBmuOneHot:
      if (v.maps == MapSet::kCombined) one_hot(encoder.combined(), trial.combined_bmu[t]);
      if (arm) one_hot(encoder.arm(), trial.arm_bmu[t]);
      if (hand) one_hot(encoder.hand(), trial.hand_bmu[t]);
      break;
    case SomInput::kRawFeatures:
      // No map at all: the combined map's inputs are the arm and hand rows together.
      if (arm || v.maps == MapSet::kCombined) {
        for (int k = 0; k < da; ++k) u[row++] = trial.z_features(k, t);
      }
      if (hand || v.maps == MapSet::kCombined) {
        for (int k = 0; k < dh; ++k) u[row++] = trial.z_features(da + k, t);
      }
      break;
  }
  NB_DEMAND(row == encoder.bmu_dims());
}

}  // namespace

void EncodedInputColumns::Write(int t, float* u) const {
  WriteSomPart(*encoder_, *trial_, t, u);
  encoder_->WriteContext(context_, trial_->action, trial_->distance[t], trial_->contact[t],
                         u + som_rows_);
}

MatrixXf BuildInputs(const InputEncoder& encoder, const EncodedTrial& trial, Context context) {
  const EncodedInputColumns columns(encoder, trial, context);
  MatrixXf u(columns.rows(), columns.steps());
  for (int t = 0; t < columns.steps(); ++t) columns.Write(t, u.col(t).data());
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
