// The learned IK network, loaded from a cached model file or trained and cached.
#pragma once

#include <filesystem>
#include <string>

#include "core/common/build_info.h"
#include "core/common/parallelism.h"
#include "sim/control/ik_network_training.h"

namespace nicobench::sim {

struct LoadedIkNetwork {
  TrainedIkNetwork model;
  bool trained = false;  // false: read from the cache file
};

// Reuses `cache_path` when it holds a network trained on this model's kinematics
// (IkKinematicsHash) with exactly `options` by the code of `source_tree` (the build's
// GeneratorSourceTree; another build of other code may train other weights, and so
// generate another dataset from the same seed); otherwise trains one and writes it there
// (atomically), replacing a stale file. An empty `source_tree` (a tree with uncommitted
// changes cannot name its code) does not check the code. A file that is not a readable IK
// network file (corrupt, truncated, another format) is an error, never silently
// overwritten: the user deletes it. @throws InputError naming the file.
LoadedIkNetwork LoadOrTrainIkNetwork(const RobotModel& model, const IkTrainingOptions& options,
                                     const std::filesystem::path& cache_path,
                                     const Parallelism& parallelism,
                                     const std::string& source_tree = GeneratorSourceTree());

}  // namespace nicobench::sim
