// The statistics of a study (study.json): every Table 1-3 figure over each seed axis as
// mean +- sd with a 95 % Student-t interval, beside the paper's value, and the paper's
// claims as paired comparisons over the seeds of each axis, with a verdict.
//
// Seed axes: "data" (dataset seed varies, model seed fixed at the base seed) and "model"
// (dataset seed fixed, model seed varies); both hold the base unit (base, base).
//
// Verdicts (the 95 % t-interval [lo, hi] of the mean paired difference, in fractions):
//   directional claims ("a > b"):   holds if lo > 0; does not hold if hi <= 0;
//                                   else not resolved at K seeds
//   no-difference claims ("a = b"): holds if -m <= lo and hi <= m (equivalence within the
//                                   margin m); does not hold if lo > m or hi < -m;
//                                   else not resolved at K seeds
// m = kEquivalenceMargin = 0.01 (one point of purity or PRA: the smallest difference the
// paper draws a conclusion from, ctx-all over ctx-no at N = 300). With fewer than 2 seeds
// every claim is not resolved. The sign and permutation p-values are reported beside the
// interval, not used by the verdict (with K seeds neither goes below 2 / 2^K).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/study/study_unit.h"

namespace nicobench::study {

inline constexpr double kEquivalenceMargin = 0.01;
inline constexpr double kConfidenceLevel = 0.95;

struct StudyAxes {
  std::vector<UnitResult> data;   // in dataset-seed order
  std::vector<UnitResult> model;  // in model-seed order
};

struct StudyDescription {
  nlohmann::json config;  // the configuration (ReproduceConfig::ToJson)
  std::string git_commit;
  std::uint64_t base_seed = 0;
  int seeds = 0;
  std::vector<Ablation> ablations;
  std::string ablation_run;
  std::vector<std::string> grid_runs;  // in grid order
};

// study.json's document (format "nicobench.study", version 1); no timings.
nlohmann::json AnalyseStudy(const StudyDescription& description, const StudyAxes& axes);

// The verdict of an interval under the rules above: "holds", "does not hold" or
// "not resolved at K seeds".
std::string Verdict(bool directional, bool has_interval, double low, double high, int seeds);

}  // namespace nicobench::study
