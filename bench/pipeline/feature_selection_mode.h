// The feature-selection vocabulary of configs and results, apart from the feature stage so
// that the config reader needs none of the stage's dependencies.
#pragma once

#include <string>

namespace nicobench::pipeline {

// How the SOM input features are chosen: kCut, our own dendrogram cut at tau; kPaper, the
// paper's 22 features (datasets/paper_features.h). The cut runs and is reported either way.
enum class FeatureSelectionMode { kCut, kPaper };
const char* FeatureSelectionModeName(FeatureSelectionMode mode);  // "cut" or "paper"
// @throws InputError "<what>: expected 'cut' or 'paper', got ..." for another name.
FeatureSelectionMode ParseFeatureSelectionMode(const std::string& name, const std::string& what);

}  // namespace nicobench::pipeline
