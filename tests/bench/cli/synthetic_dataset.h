// The synthetic dataset the CLI tests of `features` and `bench` run on.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/common/random.h"
#include "datasets/dataset_io.h"
#include "datasets/schema.h"

namespace nicobench::test {

// A dataset whose Stage-1 candidates are noisy copies of latent signals: arm columns of 3
// signals, hand columns of 2, context columns of 1 (independent), so tau = 0.7 keeps
// 3 arm, 2 hand and 1 context feature. Trials cycle through the 7 actions, 40..79 frames
// each. `other_noise`: the scale of the columns that follow no latent signal.
// `renderable`: a unit object quaternion and the object on the table, for snapshots.
inline void WriteSyntheticDataset(const std::filesystem::path& path, int trials,
                                  double other_noise, bool renderable = false) {
  DatasetMetadata metadata;
  metadata.seed = 5;
  metadata.object_names = {"cube_small", "sphere_small"};
  metadata.trials_requested = trials;
  DatasetWriter writer(path, metadata);
  std::vector<int> latent_of(kColumnCount, -1);
  int arm = 0, hand = 0;
  for (int c : Stage1Candidates()) {
    const FeatureSide side = SideOf(Columns()[c].group);
    if (side == FeatureSide::kArm) latent_of[c] = arm++ % 3;
    if (side == FeatureSide::kHand) latent_of[c] = 3 + hand++ % 2;
    if (side == FeatureSide::kContext) latent_of[c] = 5;
  }
  for (int t = 0; t < trials; ++t) {
    TrialRecord trial;
    trial.index = t;
    trial.action = t % 7;
    trial.grasp = trial.action <= 2 ? t % 2 : trial.action - 1;
    trial.object = t % 2;
    trial.seed = static_cast<std::uint64_t>(t);
    const int length = 40 + (t * 13) % 40;
    Rng rng(7, static_cast<std::uint64_t>(t));
    RowMatrixXf frames(length, kColumnCount);
    std::vector<std::int32_t> phases(length);
    for (int f = 0; f < length; ++f) {
      double latent[6];
      for (double& l : latent) l = rng.Normal();
      for (int c = 0; c < kColumnCount; ++c) {
        frames(f, c) = static_cast<float>(
            latent_of[c] >= 0 ? (0.5 + 0.01 * c) * latent[latent_of[c]] + 0.02 * rng.Normal()
                              : other_noise * rng.Normal());
      }
      phases[f] = f < length / 2 ? 0 : 1;
      frames(f, col::kTrial) = static_cast<float>(t);
      frames(f, col::kFrame) = static_cast<float>(f);
      frames(f, col::kTime) = static_cast<float>(f / 60.0);
      frames(f, col::kAction) = static_cast<float>(trial.action);
      frames(f, col::kGrasp) = static_cast<float>(trial.grasp);
      frames(f, col::kPhase) = static_cast<float>(phases[f]);
      if (renderable) {  // a unit object quaternion (w, x, y, z), object on the table
        for (int k = 0; k < 4; ++k) frames(f, col::kObjQuat + k) = k == 0 ? 1.0f : 0.0f;
        frames(f, col::kObjPos) = 0.35f;
        frames(f, col::kObjPos + 1) = -0.1f;
        frames(f, col::kObjPos + 2) = 0.6f;
      }
    }
    writer.AppendTrial(trial, frames, phases);
  }
  writer.Finish();
}

}  // namespace nicobench::test
