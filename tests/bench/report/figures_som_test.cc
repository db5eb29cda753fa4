#include "bench/report/figures_som.h"

#include <gtest/gtest.h>

#include "core/common/check.h"
#include "tests/bench/report/figure_test_util.h"
#include "tests/bench/report/synthetic_figures.h"

namespace nicobench::report {
namespace {

using testing::FigureDir;
using testing::Png;
using testing::ReadBytes;

std::uint32_t CentrePixel(const Png& png, const GridLayout& layout, int row, int col) {
  const Rect cell = layout.CellRect(row, col);
  return png.Pixel(static_cast<int>(cell.x + cell.w / 2.0),
                   static_cast<int>(cell.y + cell.h / 2.0));
}

TEST(SomLabelMapTest, TwoByTwoCellsHaveTheirPaletteColours) {
  const auto dir = FigureDir();
  SomLabelMapFigure figure;
  figure.rows = 2;
  figure.cols = 2;
  figure.labels = {0, 5, -1, 26};
  figure.label_names = testing::PhaseNames();
  figure.width = 640;
  figure.height = 480;
  DrawSomLabelMap(figure, dir / "map.png");
  Png png(dir / "map.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 640);
  EXPECT_EQ(png.height(), 480);
  EXPECT_EQ(png.Pixel(0, 0), 0xffffffu);
  const GridLayout layout = SomLabelMapLayout(figure);
  EXPECT_EQ(CentrePixel(png, layout, 0, 0), LabelColor(PaletteKind::kPhase, 0).ToHex());
  EXPECT_EQ(CentrePixel(png, layout, 0, 1), LabelColor(PaletteKind::kPhase, 5).ToHex());
  EXPECT_EQ(CentrePixel(png, layout, 1, 1), LabelColor(PaletteKind::kPhase, 26).ToHex());
  // A dead cell is grey with a cross: its centre is on the cross, a corner area is not.
  const Rect dead = layout.CellRect(1, 0);
  EXPECT_EQ(CentrePixel(png, layout, 1, 0), DeadMarkColor().ToHex());
  EXPECT_EQ(
      png.Pixel(static_cast<int>(dead.x + dead.w / 2), static_cast<int>(dead.y + dead.h * 0.1)),
      DeadColor().ToHex());
}

TEST(SomLabelMapTest, PurityShadesTowardsWhiteAndFullPurityKeepsColour) {
  const auto dir = FigureDir();
  SomLabelMapFigure figure;
  figure.rows = 1;
  figure.cols = 2;
  figure.labels = {1, 1};
  figure.purity = {1.0, 0.0};
  figure.purity_numbers = false;
  figure.palette = PaletteKind::kGrasp;
  figure.label_names = testing::GraspNames();
  figure.width = 500;
  figure.height = 300;
  DrawSomLabelMap(figure, dir / "map.png");
  Png png(dir / "map.png");
  const GridLayout layout = SomLabelMapLayout(figure);
  EXPECT_EQ(CentrePixel(png, layout, 0, 0), GraspPalette()[1].ToHex());
  EXPECT_EQ(CentrePixel(png, layout, 0, 1), Mix({1, 1, 1}, GraspPalette()[1], 0.3).ToHex());
}

TEST(SomLabelMapTest, PaperSizedMapsRenderDeterministically) {
  const auto dir = FigureDir();
  SomLabelMapFigure arm = testing::SyntheticLabelMap(35, 35, 27, false);
  arm.label_names = testing::PhaseNames();
  arm.mean_purity = 0.739;
  DrawSomLabelMap(arm, dir / "a_som_phase.png");
  DrawSomLabelMap(arm, dir / "a_som_phase_again.png");
  EXPECT_EQ(ReadBytes(dir / "a_som_phase.png"), ReadBytes(dir / "a_som_phase_again.png"));

  SomLabelMapFigure hand = testing::SyntheticLabelMap(18, 18, 6, true);
  hand.palette = PaletteKind::kGrasp;
  hand.label_names = testing::GraspNames();
  hand.title = "H-SOM dominant grasp per neuron";
  DrawSomLabelMap(hand, dir / "h_som_grasp.png");
  Png png(dir / "h_som_grasp.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), hand.width);
  EXPECT_EQ(png.Pixel(hand.width - 1, hand.height - 1), 0xffffffu);
}

TEST(SomLabelMapTest, BadInputIsRejected) {
  const auto dir = FigureDir();
  SomLabelMapFigure figure;
  figure.rows = 2;
  figure.cols = 2;
  figure.label_names = testing::GraspNames();
  figure.palette = PaletteKind::kGrasp;
  figure.labels = {0, 1, 2, 6};  // 6 is outside 0..5
  EXPECT_THROW(DrawSomLabelMap(figure, dir / "x.png"), InputError);
  figure.labels = {0, 1, 2, -2};
  EXPECT_THROW(DrawSomLabelMap(figure, dir / "x.png"), InputError);
  figure.labels = {0, 1, 2};  // wrong count
  EXPECT_THROW(DrawSomLabelMap(figure, dir / "x.png"), InputError);
  figure.labels = {0, 1, 2, 3};
  figure.purity = {0.5, 1.5, 1.0, 1.0};
  EXPECT_THROW(DrawSomLabelMap(figure, dir / "x.png"), InputError);
  figure.purity.clear();
  figure.label_names = testing::PhaseNames();  // 27 names for the 6-colour palette
  EXPECT_THROW(DrawSomLabelMap(figure, dir / "x.png"), InputError);
  figure.rows = 0;
  EXPECT_THROW(DrawSomLabelMap(figure, dir / "x.png"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(UMatrixTest, ExtremesGetTheColourMapEnds) {
  const auto dir = FigureDir();
  UMatrixFigure figure;
  figure.values = MatrixXd(2, 2);
  figure.values << 0.0, 1.0, 2.0, 4.0;
  figure.width = 600;
  figure.height = 500;
  DrawUMatrix(figure, dir / "u.png");
  Png png(dir / "u.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 600);
  EXPECT_EQ(png.height(), 500);
  const GridLayout layout = UMatrixLayout(figure);
  EXPECT_EQ(CentrePixel(png, layout, 0, 0), Sequential(0.0).ToHex());
  EXPECT_EQ(CentrePixel(png, layout, 1, 1), Sequential(1.0).ToHex());
  EXPECT_EQ(CentrePixel(png, layout, 1, 0), Sequential(0.5).ToHex());
  EXPECT_EQ(png.Pixel(2, 2), 0xffffffu);
}

TEST(UMatrixTest, PaperSizedAndDeterministic) {
  const auto dir = FigureDir();
  UMatrixFigure figure;
  figure.values = MatrixXd(35, 35);
  for (int r = 0; r < 35; ++r) {
    for (int c = 0; c < 35; ++c) figure.values(r, c) = std::sin(r * 0.3) * std::cos(c * 0.2) + 1.0;
  }
  DrawUMatrix(figure, dir / "a.png");
  DrawUMatrix(figure, dir / "b.png");
  EXPECT_EQ(ReadBytes(dir / "a.png"), ReadBytes(dir / "b.png"));
}

TEST(UMatrixTest, EmptyOrNonFiniteIsRejected) {
  const auto dir = FigureDir();
  UMatrixFigure figure;
  EXPECT_THROW(DrawUMatrix(figure, dir / "x.png"), InputError);
  figure.values = MatrixXd::Constant(2, 2, NAN);
  EXPECT_THROW(DrawUMatrix(figure, dir / "x.png"), InputError);
}

TEST(BmuTrajectoryTest, RendersWithUniqueNeuronCount) {
  const auto dir = FigureDir();
  BmuTrajectoryFigure figure = testing::SyntheticTrajectory(68);
  figure.background_labels = testing::SyntheticLabelMap(35, 35, 27, false).labels;
  DrawBmuTrajectory(figure, dir / "trajectory.png");
  DrawBmuTrajectory(figure, dir / "trajectory_again.png");
  EXPECT_EQ(ReadBytes(dir / "trajectory.png"), ReadBytes(dir / "trajectory_again.png"));
  Png png(dir / "trajectory.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), figure.width);
  EXPECT_EQ(png.height(), figure.height);
  EXPECT_EQ(png.Pixel(0, figure.height - 1), 0xffffffu);
  EXPECT_EQ(UniqueNeurons({{1, 2}, {1, 2}, {3, 4}, {1, 2}}), 2);
}

TEST(BmuTrajectoryTest, StepDotHasItsPhaseColour) {
  const auto dir = FigureDir();
  BmuTrajectoryFigure figure;
  figure.rows = 4;
  figure.cols = 4;
  figure.bmu = {{0, 0}, {3, 3}};
  figure.phase = {2, 7};
  figure.phase_names = testing::PhaseNames();
  figure.marker_every = 100;
  figure.width = 700;
  figure.height = 600;
  DrawBmuTrajectory(figure, dir / "t.png");
  Png png(dir / "t.png");
  const GridLayout layout = BmuTrajectoryLayout(figure);
  // The centre of the segment's midpoint cell (1,1) lies on the line; the dots' centres
  // carry their phase colours.
  EXPECT_EQ(CentrePixel(png, layout, 3, 3), LabelColor(PaletteKind::kPhase, 7).ToHex());
}

TEST(BmuTrajectoryTest, BadInputIsRejected) {
  const auto dir = FigureDir();
  BmuTrajectoryFigure figure = testing::SyntheticTrajectory(10);
  figure.bmu[3] = {35, 0};  // off the 35 x 35 grid
  EXPECT_THROW(DrawBmuTrajectory(figure, dir / "x.png"), InputError);
  figure = testing::SyntheticTrajectory(10);
  figure.phase.pop_back();
  EXPECT_THROW(DrawBmuTrajectory(figure, dir / "x.png"), InputError);
  figure = testing::SyntheticTrajectory(10);
  figure.phase[0] = 27;
  EXPECT_THROW(DrawBmuTrajectory(figure, dir / "x.png"), InputError);
  figure = testing::SyntheticTrajectory(10);
  figure.bmu.clear();
  figure.phase.clear();
  EXPECT_THROW(DrawBmuTrajectory(figure, dir / "x.png"), InputError);
}

}  // namespace
}  // namespace nicobench::report
