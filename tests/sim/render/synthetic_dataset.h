// A small dataset file for the render tests, written with the real DatasetWriter: one
// trial per requested action, each phase of the action's sequence `frames_per_phase`
// frames long, the arm moving between phases and the object standing on the table.
#pragma once

#include <cmath>
#include <filesystem>
#include <vector>

#include "datasets/dataset_io.h"
#include "datasets/labels.h"
#include "datasets/schema.h"
#include "sim/world/objects.h"
#include "sim/world/world.h"

namespace nicobench::render::testing {

inline void WriteSyntheticDataset(const std::filesystem::path& path,
                                  const std::vector<int>& actions, int frames_per_phase = 4,
                                  int object = 3) {
  DatasetMetadata metadata;
  metadata.seed = 7;
  for (const sim::ObjectSpec& spec : sim::AllObjects()) metadata.object_names.push_back(spec.name);
  metadata.trials_requested = static_cast<std::int64_t>(actions.size());
  DatasetWriter writer(path, metadata);
  const sim::ObjectSpec& spec = sim::AllObjects()[static_cast<std::size_t>(object)];
  const sim::PlacementRegion& region = sim::ObjectRegion();
  for (std::size_t t = 0; t < actions.size(); ++t) {
    const int action = actions[t];
    const std::vector<int>& sequence = PhaseSequence(action);
    const int length = frames_per_phase * static_cast<int>(sequence.size());
    RowMatrixXf frames = RowMatrixXf::Zero(length, kColumnCount);
    std::vector<std::int32_t> phases(static_cast<std::size_t>(length));
    const int grasp = AllowedGrasps(action).front();
    for (int k = 0; k < length; ++k) {
      const int p = k / frames_per_phase;
      phases[static_cast<std::size_t>(k)] = sequence[static_cast<std::size_t>(p)];
      frames(k, col::kTrial) = static_cast<float>(t);
      frames(k, col::kFrame) = static_cast<float>(k);
      frames(k, col::kTime) = static_cast<float>(k / 60.0);
      frames(k, col::kAction) = static_cast<float>(action);
      frames(k, col::kGrasp) = static_cast<float>(grasp);
      frames(k, col::kPhase) = static_cast<float>(sequence[static_cast<std::size_t>(p)]);
      // The arm swings forward phase by phase (degrees, within the real-robot limits).
      frames(k, col::kArmJointAnglesBegin + 1) = static_cast<float>(12.0 * p);   // r_shoulder_y
      frames(k, col::kArmJointAnglesBegin + 3) = static_cast<float>(-10.0 * p);  // r_elbow_y
      for (int j = 4; j < 13; ++j) frames(k, col::kFingerAngles + j) = static_cast<float>(6.0 * p);
      frames(k, col::kObjPos) = static_cast<float>(0.5 * (region.x_min + region.x_max));
      frames(k, col::kObjPos + 1) = static_cast<float>(0.5 * (region.y_min + region.y_max));
      frames(k, col::kObjPos + 2) =
          static_cast<float>(sim::Table().top_height_m + spec.rest_height_m);
      frames(k, col::kObjQuat) = 1.0F;
      frames(k, col::kObjectSize) = static_cast<float>(spec.bounding_radius_m);
    }
    TrialRecord record;
    record.index = static_cast<std::int64_t>(t);
    record.action = action;
    record.object = object;
    record.grasp = grasp;
    record.seed = 100 + t;
    writer.AppendTrial(record, frames, phases);
  }
  writer.Finish();
}

}  // namespace nicobench::render::testing
