#include "core/features/feature_selection.h"

#include <algorithm>

#include "core/common/check.h"

namespace nicobench::features {

const char* FeatureSideName(FeatureSide side) {
  switch (side) {
    case FeatureSide::kArm:
      return "arm";
    case FeatureSide::kHand:
      return "hand";
    case FeatureSide::kContext:
      return "context";
  }
  return "unknown";
}

FeatureSelection SelectFeatures(const Linkage& linkage, ConstRef<MatrixXd> abs_r,
                                std::span<const FeatureSide> sides, double tau,
                                const std::vector<bool>& constant) {
  const Eigen::Index d = linkage.leaves;
  NB_THROW_UNLESS(abs_r.rows() == d && abs_r.cols() == d,
                  "feature selection: |r|: expected " << d << " x " << d << ", got " << abs_r.rows()
                                                      << " x " << abs_r.cols());
  NB_THROW_UNLESS(static_cast<Eigen::Index>(sides.size()) == d,
                  "feature selection: sides: expected " << d << ", got " << sides.size());
  NB_THROW_UNLESS(
      constant.empty() || static_cast<Eigen::Index>(constant.size()) == d,
      "feature selection: constant flags: expected 0 or " << d << ", got " << constant.size());
  const auto is_constant = [&](int i) { return !constant.empty() && constant[i]; };

  FeatureSelection selection;
  selection.tau = tau;
  selection.cluster_of = CutAtHeight(linkage, tau);
  const int clusters =
      d == 0 ? 0 : *std::max_element(selection.cluster_of.begin(), selection.cluster_of.end()) + 1;
  selection.clusters.resize(clusters);
  for (int i = 0; i < d; ++i) selection.clusters[selection.cluster_of[i]].push_back(i);

  selection.representative.assign(clusters, -1);
  for (int c = 0; c < clusters; ++c) {
    const std::vector<int>& members = selection.clusters[c];
    double best_score = -1.0;
    for (int i : members) {  // ascending index, strict '>' keeps the lowest on ties
      if (is_constant(i)) continue;
      double score = 1.0;  // a singleton stands for itself
      if (members.size() > 1) {
        double sum = 0.0;
        for (int j : members) {
          if (j != i) sum += abs_r(i, j);
        }
        score = sum / static_cast<double>(members.size() - 1);
      }
      if (score > best_score) {
        best_score = score;
        selection.representative[c] = i;
      }
    }
    if (selection.representative[c] >= 0) selection.selected.push_back(selection.representative[c]);
  }
  std::sort(selection.selected.begin(), selection.selected.end());
  for (int i : selection.selected) {
    switch (sides[i]) {
      case FeatureSide::kArm:
        selection.arm.push_back(i);
        break;
      case FeatureSide::kHand:
        selection.hand.push_back(i);
        break;
      case FeatureSide::kContext:
        selection.context.push_back(i);
        break;
    }
  }
  return selection;
}

}  // namespace nicobench::features
