#include "core/features/feature_selection.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/common/check.h"
#include "core/features/correlation.h"

namespace nicobench::features {
namespace {

// Six candidates in three obvious groups:
//   {0, 1, 5} (arm): |r01| = 0.9, |r05| = 0.8, |r15| = 0.95
//   {2, 3} (hand):   |r23| = 0.9
//   {4} (context):   |r| = 0.1 to everything, as are all cross-group pairs.
// Mean |r| to the other members: 0 -> 0.85, 1 -> 0.925, 5 -> 0.875, so 1 represents the
// arm group; 2 and 3 tie at 0.9, so the lower index 2 represents the hand group.
// Ward heights: within groups <= 0.2; any cross-group merge is above 1 (e.g. {2,3} + {4}:
// sqrt((2*0.9^2 + 2*0.9^2 - 0.1^2)/3) = 1.04), so tau = 0.7 cuts between the groups.
MatrixXd GroupedAbsR() {
  MatrixXd r = MatrixXd::Constant(6, 6, 0.1);
  r.diagonal().setOnes();
  const auto set = [&](int i, int j, double v) { r(i, j) = r(j, i) = v; };
  set(0, 1, 0.9);
  set(0, 5, 0.8);
  set(1, 5, 0.95);
  set(2, 3, 0.9);
  return r;
}

const std::vector<FeatureSide> kSides = {FeatureSide::kArm,     FeatureSide::kArm,
                                         FeatureSide::kHand,    FeatureSide::kHand,
                                         FeatureSide::kContext, FeatureSide::kArm};

TEST(FeatureSelectionTest, CutRepresentativesAndSplit) {
  const MatrixXd r = GroupedAbsR();
  const Linkage l = WardLinkage(CorrelationDistance(r));
  const FeatureSelection s = SelectFeatures(l, r, kSides, 0.7);
  EXPECT_EQ(s.tau, 0.7);
  EXPECT_EQ(s.cluster_of, (std::vector<int>{0, 0, 1, 1, 2, 0}));
  ASSERT_EQ(s.clusters.size(), 3u);
  EXPECT_EQ(s.clusters[0], (std::vector<int>{0, 1, 5}));
  EXPECT_EQ(s.clusters[1], (std::vector<int>{2, 3}));
  EXPECT_EQ(s.clusters[2], (std::vector<int>{4}));
  EXPECT_EQ(s.representative, (std::vector<int>{1, 2, 4}));
  EXPECT_EQ(s.selected, (std::vector<int>{1, 2, 4}));
  EXPECT_EQ(s.arm, (std::vector<int>{1}));
  EXPECT_EQ(s.hand, (std::vector<int>{2}));
  EXPECT_EQ(s.context, (std::vector<int>{4}));
}

TEST(FeatureSelectionTest, LowTauKeepsEverything) {
  const MatrixXd r = GroupedAbsR();
  const FeatureSelection s = SelectFeatures(WardLinkage(CorrelationDistance(r)), r, kSides, 0.01);
  EXPECT_EQ(s.selected, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(s.arm, (std::vector<int>{0, 1, 5}));
  EXPECT_EQ(s.hand, (std::vector<int>{2, 3}));
}

TEST(FeatureSelectionTest, ConstantCandidatesAreNeverSelected) {
  const MatrixXd r = GroupedAbsR();
  const Linkage l = WardLinkage(CorrelationDistance(r));
  std::vector<bool> constant(6, false);
  constant[1] = true;  // the arm group's best member: the next best, 5 (0.875), wins
  constant[4] = true;  // the context singleton: its cluster has no representative
  const FeatureSelection s = SelectFeatures(l, r, kSides, 0.7, constant);
  EXPECT_EQ(s.representative, (std::vector<int>{5, 2, -1}));
  EXPECT_EQ(s.selected, (std::vector<int>{2, 5}));
  EXPECT_EQ(s.arm, (std::vector<int>{5}));
  EXPECT_TRUE(s.context.empty());
}

TEST(FeatureSelectionTest, RejectsMismatchedSizes) {
  const MatrixXd r = GroupedAbsR();
  const Linkage l = WardLinkage(CorrelationDistance(r));
  const std::vector<FeatureSide> short_sides(5, FeatureSide::kArm);
  EXPECT_THROW(SelectFeatures(l, r, short_sides, 0.7), InputError);
  EXPECT_THROW(SelectFeatures(l, r.topLeftCorner(5, 5), kSides, 0.7), InputError);
  EXPECT_THROW(SelectFeatures(l, r, kSides, 0.7, std::vector<bool>(3, false)), InputError);
  EXPECT_THROW(SelectFeatures(l, r, kSides, -0.1), InputError);
  EXPECT_STREQ(FeatureSideName(FeatureSide::kHand), "hand");
}

}  // namespace
}  // namespace nicobench::features
