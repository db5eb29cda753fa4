// `nicobench reproduce`: the whole paper end to end on one configuration.
//
//   generate   the dataset, reused from datasets/generated/ when one was made with the same
//              configuration and simulator code (keyed by a hash of both)
//   features   Stage 1, |Pearson r|, Ward, cut at tau           -> features/features.json
//   som        windows, A-SOM and H-SOM, grid search            -> som/som.h5, som/som.json
//   esn        the ESN grid (runs x 4 contexts), single trial   -> esn/esn.json
//   prediction next-primitive prediction and imagination        -> esn/prediction.json,
//              on the ESN stage's inputs                         esn/prediction_models/
//   throughput every `bench` stage at 1 and 2 threads          -> throughput, scaling
//   snapshots  one contact sheet per action (EGL)               -> snapshots/sheet_<action>.png
//   report     results.json, report.md, figures/*.png
//
// results.json is written last (atomically), so a failed run never leaves one that looks
// complete.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "bench/pipeline/reproduce_config.h"

namespace nicobench::pipeline {

struct ReproduceOptions {
  ReproduceConfig config;
  std::filesystem::path out_dir;  // empty: results/runs/<UTC time>-<short commit>/
  int threads = 0;                // 0: all cores (generation workers and stage threads)
  bool reuse_dataset = true;
  bool progress = true;
};

// The dataset file for `config` under `cache_dir`, named by a hash of the configuration and
// of the simulator's source tree; empty when the tree has uncommitted changes (no reuse).
std::filesystem::path CachedDatasetPath(const ReproduceConfig& config,
                                        const std::filesystem::path& cache_dir);

// Points `results`/latest at the run directory `out` (a relative link) when `out` lies inside
// `results`; a run elsewhere (e.g. --out /tmp/x, or a test's directory) leaves the link alone.
// @return whether the link now points at `out`.
bool LinkLatestRun(const std::filesystem::path& out,
                   const std::filesystem::path& results = "results");

// Runs every stage and returns results.json's content (also written to out_dir).
// @throws InputError for bad configuration or data; EGL absence only skips snapshots.
nlohmann::json RunReproduce(const ReproduceOptions& options);

}  // namespace nicobench::pipeline
