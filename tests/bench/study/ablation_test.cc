#include "bench/study/ablation.h"

#include <gtest/gtest.h>

#include "core/common/check.h"

namespace nicobench::study {
namespace {

TEST(AblationTest, ParsesAllNoneAndListsInCanonicalOrder) {
  EXPECT_EQ(ParseAblationList("all").size(), std::size(kAllAblations));
  EXPECT_TRUE(ParseAblationList("none").empty());
  EXPECT_TRUE(ParseAblationList("").empty());
  const std::vector<Ablation> list = ParseAblationList("no_bias,raw,raw");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0], Ablation::kRaw);
  EXPECT_EQ(list[1], Ablation::kNoBias);
  for (Ablation a : kAllAblations) {
    EXPECT_EQ(ParseAblationList(std::string(AblationName(a))), std::vector<Ablation>{a});
  }
  EXPECT_THROW(ParseAblationList("raw,pca"), InputError);
}

// 35x35 + 18x18 = 1,549 neurons -> 39x39 = 1,521, the size; the small preset's
// 20x20 + 12x12 = 544 -> 23x23 = 529.
TEST(AblationTest, CombinedMapHasAboutTheSameNeurons) {
  EXPECT_EQ(CombinedSide(35 * 35, 18 * 18), 39);
  EXPECT_EQ(CombinedSide(20 * 20, 12 * 12), 23);
}

}  // namespace
}  // namespace nicobench::study
