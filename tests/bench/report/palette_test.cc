#include "bench/report/palette.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "bench/report/plot.h"
#include "core/common/check.h"

namespace nicobench::report {
namespace {

double Distance(const Rgb& a, const Rgb& b) {
  return std::sqrt((a.r - b.r) * (a.r - b.r) + (a.g - b.g) * (a.g - b.g) +
                   (a.b - b.b) * (a.b - b.b));
}

TEST(PaletteTest, PhasePaletteHas27DistinctNonGreyColours) {
  const std::vector<Rgb>& palette = PhasePalette();
  ASSERT_EQ(palette.size(), 27u);
  for (std::size_t i = 0; i < palette.size(); ++i) {
    for (std::size_t j = i + 1; j < palette.size(); ++j) {
      EXPECT_GT(Distance(palette[i], palette[j]), 0.1) << i << " vs " << j;
    }
    EXPECT_GT(Distance(palette[i], DeadColor()), 0.15) << i;
    EXPECT_GT(Distance(palette[i], {1, 1, 1}), 0.15) << i;
  }
}

TEST(PaletteTest, GraspPaletteHasSixColours) {
  ASSERT_EQ(GraspPalette().size(), 6u);
  std::set<std::uint32_t> hex;
  for (const Rgb& c : GraspPalette()) hex.insert(c.ToHex());
  EXPECT_EQ(hex.size(), 6u);
}

TEST(PaletteTest, LabelColorRejectsOutOfRange) {
  EXPECT_NO_THROW(LabelColor(PaletteKind::kGrasp, 5));
  EXPECT_THROW(LabelColor(PaletteKind::kGrasp, 6), InputError);
  EXPECT_THROW(LabelColor(PaletteKind::kPhase, -1), InputError);
  EXPECT_THROW(LabelColor(PaletteKind::kPhase, 27), InputError);
}

TEST(PaletteTest, HexRoundTripAndMix) {
  EXPECT_EQ(Rgb::FromHex(0x12abef).ToHex(), 0x12abefu);
  EXPECT_EQ(Mix(Rgb::FromHex(0x000000), Rgb::FromHex(0xffffff), 0.5).ToHex(), 0x808080u);
  EXPECT_EQ(Sequential(0.0).ToHex(), 0x440154u);
  EXPECT_EQ(Sequential(1.0).ToHex(), 0xfde725u);
  EXPECT_EQ(Sequential(-3.0).ToHex(), 0x440154u);
  EXPECT_EQ(Sequential(NAN).ToHex(), 0x440154u);
}

TEST(PlotTest, NiceTicksAreRoundAndCover) {
  EXPECT_EQ(NiceTicks(0.0, 1.0, 6),
            (std::vector<double>{0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0}));
  const std::vector<double> ticks = NiceTicks(3.0, 97.0, 6);
  EXPECT_EQ(ticks.front(), 20.0);
  EXPECT_EQ(ticks.back(), 80.0);
  double lo = 3.0, hi = 97.0;
  NiceRange(lo, hi, 6);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 100.0);
  EXPECT_EQ(FormatTick(0.25, 0.25), "0.25");
  EXPECT_EQ(FormatTick(40.0, 20.0), "40");
  EXPECT_EQ(FormatTick(0.5, 0.1), "0.5");
  EXPECT_EQ(FormatTick(7.5, 2.5), "7.5");
  EXPECT_EQ(FormatTick(2e6, 1e6), "2e+06");
  EXPECT_FALSE(NiceTicks(2.0, 2.0, 5).empty());
}

TEST(PlotTest, LinearScaleMapsEnds) {
  const LinearScale scale{0.0, 10.0, 100.0, 200.0};
  EXPECT_DOUBLE_EQ(scale(0.0), 100.0);
  EXPECT_DOUBLE_EQ(scale(10.0), 200.0);
  EXPECT_DOUBLE_EQ(scale(2.5), 125.0);
}

}  // namespace
}  // namespace nicobench::report
