// `nicobench study`: the configuration's stages over K seeds on two axes and the
// ablations, then intervals and paired claims (study_analysis.h).
//
//   units     data axis (dataset seed base+k, model seed base) and model axis (dataset seed
//             base, model seed base+k), k = 0..K-1; (base, base) is run once
//   datasets  one per dataset seed, reused from datasets/generated/ like `reproduce`
//             (CachedDatasetPath), or kept in DIR/datasets/ when the tree is not committed
//   per unit  features, SOMs, the grid (R1/R5/R8/R9 x 4 contexts), each ablation at the
//             ablation run -> DIR/seeds/d<dataset>-m<model>.json, atomically
//   mpirun    units dealt out over the ranks, results gathered to rank 0 (RunStudy)
//   resume    a unit whose file is present with the same key (configuration, ablations,
//             and the git trees of the code its figures come from: core, sim, datasets,
//             bench/pipeline, bench/configs, the unit runner; with uncommitted changes
//             there, the commit marked dirty) is read back instead of run again
//   outputs   DIR/study.json (no timings: the same study gives the same bytes),
//             DIR/study.md, DIR/figures/forest.png, DIR/study_timings.json
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "bench/pipeline/reproduce_config.h"
#include "bench/study/ablation.h"
#include "core/distributed/communicator.h"

namespace nicobench::study {

inline constexpr int kMaxSeeds = 100;

struct StudyOptions {
  pipeline::ReproduceConfig config;  // base seed = config.seed
  int seeds = 5;
  std::vector<Ablation> ablations{std::begin(kAllAblations), std::end(kAllAblations)};
  std::filesystem::path out_dir;  // empty: results/studies/<preset>-s<seed>-k<K>/
  int threads = 0;
  bool progress = true;
  // Stop after this many units were run (not read back), as if interrupted; 0: no limit.
  // For the resume test.
  int stop_after_units = 0;
};

// `ranks` (null: Communicator::World()): with more than one rank (mpirun), rank 0 decides
// which units are left to run, the datasets they need are produced over the ranks, the units
// are dealt out over the ranks (each writes its units' files), and their results are
// gathered to rank 0, which writes the study's files: those of one process but for the
// timings.
// @return study.json's document (also written) on rank 0, or null when stopped early and
// on the other ranks.
// @throws InputError for bad options, configuration or data.
nlohmann::json RunStudy(const StudyOptions& options, const Communicator* ranks = nullptr);

// The default output directory of `options`.
std::filesystem::path DefaultStudyDir(const StudyOptions& options);

}  // namespace nicobench::study
