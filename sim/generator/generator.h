// The parallel, deterministic dataset generator: N trials across T worker processes,
// written in trial order to one HDF5 dataset (datasets/dataset_io.h).
//
// Workers are processes, not threads: ODE's quick stepper draws from a process-global
// random state, so each worker owns its ODE (initialised after fork), its World and
// TrialRunner, and seeds ODE per trial (TrialPlan::ode_seed). The parent loads the robot
// model, forks the workers, hands out trials one at a time through a counter in shared
// memory (dynamic scheduling balances unequal trials), reads each finished trial from the
// worker's pipe and appends the trials in trial order with DatasetWriter. Since a trial's
// data depends only on (run seed, trial index), the file's /frames are byte-identical for
// any worker count, and for any split into shards.
//
// Sharding: shard I of K generates the contiguous trials [N I / K, N (I + 1) / K) into a
// shard file; MergeDatasets joins the K shard files into the complete dataset.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "core/common/parallelism.h"
#include "datasets/dataset_io.h"
#include "sim/generator/trial_runner.h"

namespace nicobench::sim {

struct GenerateOptions {
  std::int64_t trials = 4200;  // of the whole run (all shards)
  std::uint64_t seed = 1;
  int workers = 1;  // worker processes (>= 1)
  ShardSpec shard;  // {0, 1}: the whole run
  TrialRunnerOptions runner;
  bool progress = true;  // a progress line on a terminal (trials/s, ETA)
};

struct GenerationStats {
  std::int64_t trials = 0;  // generated (this shard)
  std::int64_t frames = 0;
  FailureCounts retries{};  // failed attempts by cause (index = FailureCause)
  FailurePhaseCounts retry_phases{};  // the same by cause and the phase they failed in
  std::int64_t pose_resamples = 0;  // reachable sampling's redrawn object positions
  std::int64_t trials_retried = 0;  // trials with at least one failed attempt
  int workers = 0;
  double wall_seconds = 0.0;

  std::int64_t total_retries() const;
  double frames_per_second() const { return wall_seconds > 0 ? frames / wall_seconds : 0.0; }
  double trials_per_second() const { return wall_seconds > 0 ? trials / wall_seconds : 0.0; }
  // Simulated seconds per wall second (frames / 60 / wall).
  double real_time_factor() const { return frames_per_second() / 60.0; }
  // {"trials":..,"frames":..,"mean_frames_per_trial":..,"retries":{"object_dropped":..,..},
  //  "retry_phases":{"timeout":{"closing":..},..},"workers":..,"wall_seconds":..,
  //  "frames_per_second":..}
  std::string ToJson() const;
  // The additive part (counts and wall seconds), stored in the file's generation_stats
  // attribute, which MergeDatasets sums key by key over shards.
  std::string FileJson() const;
};

// The trials [begin, end) of shard `shard` of a run of `trials`.
// @throws InputError if the shard spec is invalid.
std::pair<std::int64_t, std::int64_t> ShardRange(std::int64_t trials, const ShardSpec& shard);

// Runs trials [begin, end) of the run across options.workers processes and calls `sink`
// with every trial's result in ascending trial order (from the calling thread).
// @throws InternalError when a worker fails (a trial exhausted its attempts) or dies.
GenerationStats GenerateTrials(const RobotModel& model, const GenerateOptions& options,
                               std::int64_t begin, std::int64_t end,
                               const std::function<void(TrialResult&&)>& sink);

// Generates the dataset (this shard of it) into `out` (written atomically).
// @throws InputError for invalid options (trials < 1, workers < 1, bad shard).
// When the learned_ik mechanism is on, loads the IK network from `cache_path` (or trains
// and writes it there, LoadOrTrainIkNetwork) into runner->ik_network. Returns one line
// saying what it did ("" when learned_ik is off).
std::string AttachIkNetwork(const RobotModel& model, TrialRunnerOptions* runner,
                            const std::filesystem::path& cache_path,
                            const Parallelism& parallelism);

GenerationStats GenerateDataset(const RobotModel& model, const GenerateOptions& options,
                                const std::filesystem::path& out);

}  // namespace nicobench::sim
