#include "bench/pipeline/feature_selection_mode.h"

#include "core/common/check.h"

namespace nicobench::pipeline {

const char* FeatureSelectionModeName(FeatureSelectionMode mode) {
  return mode == FeatureSelectionMode::kPaper ? "paper" : "cut";
}

FeatureSelectionMode ParseFeatureSelectionMode(const std::string& name, const std::string& what) {
  if (name == "cut") return FeatureSelectionMode::kCut;
  NB_THROW_UNLESS(name == "paper", what << ": expected 'cut' or 'paper', got '" << name << "'");
  return FeatureSelectionMode::kPaper;
}

}  // namespace nicobench::pipeline
