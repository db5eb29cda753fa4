#include "core/windowing/windowing.h"

#include <algorithm>
#include <map>

#include "core/common/check.h"
#include "core/common/random.h"

namespace nicobench::windowing {

Eigen::Index WindowsPerTrial(std::int64_t length, const WindowParams& params) {
  NB_THROW_UNLESS(params.width >= 1, "windowing: width: expected >= 1, got " << params.width);
  NB_THROW_UNLESS(params.stride >= 1, "windowing: stride: expected >= 1, got " << params.stride);
  NB_THROW_UNLESS(length >= 0, "windowing: trial length: expected >= 0, got " << length);
  if (length < params.width) return 0;
  return static_cast<Eigen::Index>((length - params.width) / params.stride + 1);
}

Windows MakeWindows(ConstRef<MatrixXf> frames, std::span<const int> feature_rows,
                    const TrialSpans& trials, const FrameLabels& labels, const WindowParams& params,
                    const Parallelism& parallelism) {
  const Eigen::Index n_frames = frames.cols();
  const Eigen::Index d = static_cast<Eigen::Index>(feature_rows.size());
  for (Eigen::Index i = 0; i < d; ++i) {
    NB_THROW_UNLESS(feature_rows[i] >= 0 && feature_rows[i] < frames.rows(),
                    "windowing: feature " << i << ": expected a frame row in [0, " << frames.rows()
                                          << "), got " << feature_rows[i]);
  }
  NB_THROW_UNLESS(trials.start.size() == trials.length.size(),
                  "windowing: trials: expected as many starts as lengths, got "
                      << trials.start.size() << " and " << trials.length.size());
  const auto check_labels = [&](std::span<const std::int32_t> values, const char* name) {
    NB_THROW_UNLESS(static_cast<Eigen::Index>(values.size()) == n_frames,
                    "windowing: " << name << " labels: expected one per frame (" << n_frames
                                  << "), got " << values.size());
  };
  check_labels(labels.phase, "phase");
  check_labels(labels.action, "action");
  check_labels(labels.grasp, "grasp");

  // First window of every trial (prefix sum), so trials can be filled in parallel.
  const std::size_t n_trials = trials.start.size();
  std::vector<Eigen::Index> first(n_trials + 1, 0);
  for (std::size_t t = 0; t < n_trials; ++t) {
    const std::int64_t begin = trials.start[t], length = trials.length[t];
    NB_THROW_UNLESS(begin >= 0 && length >= 0 && begin + length <= n_frames,
                    "windowing: trial " << t << ": expected frames inside [0, " << n_frames
                                        << "), got start " << begin << " length " << length);
    first[t + 1] = first[t] + WindowsPerTrial(length, params);
  }
  const Eigen::Index total = first[n_trials];

  Windows out;
  out.width = params.width;
  out.stride = params.stride;
  out.features.resize(d, total);
  out.trial.resize(total);
  out.start.resize(total);
  out.phase.resize(total);
  out.action.resize(total);
  out.grasp.resize(total);
  const double inv_width = 1.0 / params.width;
  const auto trial_count = static_cast<std::int64_t>(n_trials);
#pragma omp parallel num_threads(parallelism.num_threads())
  {
    VectorXd sum(d);
#pragma omp for schedule(dynamic, 16)
    for (std::int64_t t = 0; t < trial_count; ++t) {
      for (Eigen::Index w = first[t]; w < first[t + 1]; ++w) {
        const std::int64_t start = (w - first[t]) * params.stride;
        const Eigen::Index column0 = trials.start[t] + start;
        sum.setZero();
        for (int f = 0; f < params.width; ++f) {
          const float* column = frames.data() + (column0 + f) * frames.outerStride();
          for (Eigen::Index i = 0; i < d; ++i) sum(i) += column[feature_rows[i]];
        }
        out.features.col(w) = (sum * inv_width).cast<float>();
        const Eigen::Index central = column0 + params.width / 2;
        out.trial[w] = static_cast<std::int32_t>(t);
        out.start[w] = static_cast<std::int32_t>(start);
        out.phase[w] = labels.phase[central];
        out.action[w] = labels.action[central];
        out.grasp[w] = labels.grasp[central];
      }
    }
  }
  return out;
}

std::vector<Eigen::Index> StratifyByAction(std::span<const std::int32_t> action,
                                           std::uint64_t seed) {
  std::map<std::int32_t, std::vector<Eigen::Index>> by_action;  // ordered: ascending action
  for (std::size_t w = 0; w < action.size(); ++w) {
    NB_THROW_UNLESS(action[w] >= 0, "stratification: window "
                                        << w << ": expected an action >= 0, got " << action[w]);
    by_action[action[w]].push_back(static_cast<Eigen::Index>(w));
  }
  if (by_action.empty()) return {};
  std::size_t smallest = action.size();
  for (const auto& [label, members] : by_action) smallest = std::min(smallest, members.size());

  Rng rng(seed, Stream::kWindowStratification);
  std::vector<Eigen::Index> kept;
  kept.reserve(smallest * by_action.size());
  for (auto& [label, members] : by_action) {
    rng.Shuffle(members);
    kept.insert(kept.end(), members.begin(),
                members.begin() + static_cast<std::ptrdiff_t>(smallest));
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

Windows SelectWindows(const Windows& windows, std::span<const Eigen::Index> indices) {
  Windows out;
  out.width = windows.width;
  out.stride = windows.stride;
  const auto n = static_cast<Eigen::Index>(indices.size());
  out.features.resize(windows.features.rows(), n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index w = indices[k];
    NB_THROW_UNLESS(w >= 0 && w < windows.size(), "select windows: index " << k << ": expected [0, "
                                                                           << windows.size()
                                                                           << "), got " << w);
    out.features.col(k) = windows.features.col(w);
    out.trial.push_back(windows.trial[w]);
    out.start.push_back(windows.start[w]);
    out.phase.push_back(windows.phase[w]);
    out.action.push_back(windows.action[w]);
    out.grasp.push_back(windows.grasp[w]);
  }
  return out;
}

}  // namespace nicobench::windowing
