#include "datasets/labels.h"

#include <gtest/gtest.h>

#include <set>

#include "core/common/check.h"

namespace nicobench {
namespace {

TEST(LabelsTest, VocabularySizesAndOrder) {
  EXPECT_EQ(ActionNames().size(), 7u);
  EXPECT_EQ(PhaseNames().size(), 27u);
  EXPECT_EQ(GraspNames().size(), 6u);
  EXPECT_EQ(ActionNames()[0], "pick");
  EXPECT_EQ(ActionNames()[6], "wave");
  EXPECT_EQ(PhaseNames()[0], "preshape");
  EXPECT_EQ(PhaseNames()[8], "open-after-eat");
  EXPECT_EQ(PhaseNames()[15], "push");
  EXPECT_EQ(PhaseNames()[26], "lower-arm");
  EXPECT_EQ(GraspNames()[1], "precision");
  EXPECT_EQ(ActionIndex("tap"), static_cast<int>(Action::kTap));
  EXPECT_EQ(GraspIndex("point"), static_cast<int>(Grasp::kPoint));
  EXPECT_EQ(PhaseIndex("eat-hold"), 7);
  EXPECT_THROW(PhaseIndex("hold"), InputError);
  EXPECT_THROW(ActionIndex("Pick"), InputError);
}

TEST(LabelsTest, SequencesCoverEveryPhaseWithTheDocumentedSharing) {
  const std::vector<size_t> lengths = {6, 6, 8, 5, 5, 4, 4};
  std::vector<int> users(kPhaseCount, 0);
  for (int a = 0; a < kActionCount; ++a) {
    const auto& sequence = PhaseSequence(a);
    EXPECT_EQ(sequence.size(), lengths[a]) << ActionNames()[a];
    EXPECT_EQ(sequence.front(), PhaseIndex("preshape"));
    std::set<int> unique(sequence.begin(), sequence.end());
    EXPECT_EQ(unique.size(), sequence.size());
    for (int p : sequence) ++users[p];
  }
  EXPECT_EQ(users[PhaseIndex("preshape")], 7);
  EXPECT_EQ(users[PhaseIndex("move-to-grasp")], 3);
  EXPECT_EQ(users[PhaseIndex("closing")], 3);
  EXPECT_EQ(users[PhaseIndex("lift")], 2);
  int total = 0;
  for (int p = 0; p < kPhaseCount; ++p) {
    EXPECT_GE(users[p], 1) << PhaseNames()[p];
    total += users[p];
  }
  EXPECT_EQ(total, 38);
  EXPECT_EQ(PhaseSequence(ActionIndex("eat"))[3], PhaseIndex("move-to-eat"));
  EXPECT_EQ(PhaseSequence(ActionIndex("wave")), (std::vector<int>{0, 24, 25, 26}));
}

TEST(LabelsTest, AllowedGrasps) {
  for (auto action : {"pick", "eat", "place"}) {
    EXPECT_EQ(AllowedGrasps(ActionIndex(action)), (std::vector<int>{0, 1}));
  }
  EXPECT_EQ(AllowedGrasps(ActionIndex("push")), std::vector<int>{GraspIndex("push")});
  EXPECT_EQ(AllowedGrasps(ActionIndex("tap")), std::vector<int>{GraspIndex("tap")});
  EXPECT_EQ(AllowedGrasps(ActionIndex("point")), std::vector<int>{GraspIndex("point")});
  EXPECT_EQ(AllowedGrasps(ActionIndex("wave")), std::vector<int>{GraspIndex("wave")});
}

}  // namespace
}  // namespace nicobench
