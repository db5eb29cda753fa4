#include "sim/control/ik_network_cache.h"

#include "core/common/check.h"
#include "datasets/ik_model_file.h"

namespace nicobench::sim {

LoadedIkNetwork LoadOrTrainIkNetwork(const RobotModel& model, const IkTrainingOptions& options,
                                     const std::filesystem::path& cache_path,
                                     const Parallelism& parallelism,
                                     const std::string& source_tree) {
  ValidateIkTrainingOptions(options);
  LoadedIkNetwork loaded;
  if (std::filesystem::exists(cache_path)) {
    TrainedIkNetwork cached;
    bool current_version = false;
    try {
      // A cache written by an older nicobench (another file format version) is stale, like
      // one trained on other kinematics or options.
      current_version =
          datasets::ReadIkModelFormatVersion(cache_path) == datasets::kIkModelFormatVersion;
      if (current_version) cached = datasets::ReadIkModel(cache_path);
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) +
                       " (the IK network cache is unreadable; delete it to retrain)");
    }
    if (current_version && cached.kinematics_hash == IkKinematicsHash(model) &&
        DescribeIkTrainingOptions(cached.options) == DescribeIkTrainingOptions(options) &&
        (source_tree.empty() || cached.source_tree == source_tree)) {
      loaded.model = std::move(cached);
      return loaded;
    }
  }
  loaded.model = TrainIkNetwork(model, options, parallelism);
  loaded.model.source_tree = source_tree;
  loaded.trained = true;
  datasets::WriteIkModel(cache_path, loaded.model);
  return loaded;
}

}  // namespace nicobench::sim
