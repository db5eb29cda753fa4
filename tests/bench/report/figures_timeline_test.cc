#include "bench/report/figures_timeline.h"

#include <gtest/gtest.h>

#include "core/common/check.h"
#include "tests/bench/report/figure_test_util.h"
#include "tests/bench/report/synthetic_figures.h"

namespace nicobench::report {
namespace {

using testing::FigureDir;
using testing::Png;
using testing::ReadBytes;

TEST(PhaseTimelineTest, TrackAccuracyCountsMatches) {
  EXPECT_DOUBLE_EQ(TrackAccuracy({1, 2, 3, 4}, {1, 2, 0, 4}), 0.75);
  EXPECT_DOUBLE_EQ(TrackAccuracy({1}, {1}), 1.0);
}

TEST(PhaseTimelineTest, PaperSizedTimelineRendersDeterministically) {
  const auto dir = FigureDir();
  const PhaseTimelineFigure figure = testing::SyntheticTimeline(64);
  DrawPhaseTimeline(figure, dir / "timeline.png");
  DrawPhaseTimeline(figure, dir / "timeline_again.png");
  EXPECT_EQ(ReadBytes(dir / "timeline.png"), ReadBytes(dir / "timeline_again.png"));
  Png png(dir / "timeline.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), figure.width);
  EXPECT_EQ(png.height(), figure.height);
  EXPECT_EQ(png.Pixel(2, figure.height - 2), 0xffffffu);
}

TEST(PhaseTimelineTest, GroundTruthBandHasPhaseColour) {
  const auto dir = FigureDir();
  PhaseTimelineFigure figure;
  figure.phase_names = testing::PhaseNames();
  figure.ground_truth = {4, 4, 4, 4};
  figure.arm_distribution = MatrixXd::Zero(4, 27);
  figure.hand_distribution = MatrixXd::Zero(4, 27);
  figure.width = 800;
  figure.height = 500;
  DrawPhaseTimeline(figure, dir / "t.png");
  Png png(dir / "t.png");
  // The band spans x = 110 .. (width - legend) at y = 56 .. 82.
  EXPECT_EQ(png.Pixel(200, 69), LabelColor(PaletteKind::kPhase, 4).ToHex());
}

TEST(PhaseTimelineTest, BadInputIsRejected) {
  const auto dir = FigureDir();
  PhaseTimelineFigure figure = testing::SyntheticTimeline(10);
  figure.predictions[0].labels.pop_back();
  EXPECT_THROW(DrawPhaseTimeline(figure, dir / "x.png"), InputError);
  figure = testing::SyntheticTimeline(10);
  figure.predictions[1].labels[2] = 30;
  EXPECT_THROW(DrawPhaseTimeline(figure, dir / "x.png"), InputError);
  figure = testing::SyntheticTimeline(10);
  figure.arm_distribution = MatrixXd::Zero(10, 26);
  EXPECT_THROW(DrawPhaseTimeline(figure, dir / "x.png"), InputError);
  figure = testing::SyntheticTimeline(10);
  figure.hand_distribution(0, 0) = -1.0;
  EXPECT_THROW(DrawPhaseTimeline(figure, dir / "x.png"), InputError);
  figure = PhaseTimelineFigure{};
  figure.phase_names = testing::PhaseNames();
  EXPECT_THROW(DrawPhaseTimeline(figure, dir / "x.png"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

}  // namespace
}  // namespace nicobench::report
