#include "bench/report/figures_charts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/common/check.h"
#include "tests/bench/report/figure_test_util.h"

namespace nicobench::report {
namespace {

using testing::FigureDir;
using testing::Png;
using testing::ReadBytes;

LineChartFigure QeTeChart() {
  LineChartFigure figure;
  figure.title = "A-SOM training";
  figure.x_label = "epoch";
  figure.y_label = "error";
  LineSeries qe{"quantization error", {}, {}};
  LineSeries te{"topographic error", {}, {}};
  for (int e = 0; e < 20; ++e) {
    qe.x.push_back(e);
    qe.y.push_back(2.0 * std::exp(-0.2 * e) + 0.3);
    te.x.push_back(e);
    te.y.push_back(0.4 * std::exp(-0.1 * e) + 0.05);
  }
  figure.series = {qe, te};
  return figure;
}

BarChartFigure ThroughputChart() {
  BarChartFigure figure;
  figure.title = "Throughput at 1 and 2 threads";
  figure.y_label = "speed-up vs 1 thread";
  figure.groups = {"generate", "features", "windowing", "som_train", "som_bmu", "esn_train"};
  figure.series_names = {"1 thread", "2 threads"};
  figure.values = {{1, 1, 1, 1, 1, 1}, {1.9, 1.7, 1.95, 1.6, 1.98, 1.4}};
  figure.value_decimals = 2;
  return figure;
}

TEST(SeriesColorTest, FirstColoursAreDistinct) {
  std::set<std::uint32_t> colors;
  for (int i = 0; i < 18; ++i) colors.insert(SeriesColor(i).ToHex());
  EXPECT_EQ(colors.size(), 18u);
}

TEST(LineChartTest, RendersRequestedSizeDeterministically) {
  const auto dir = FigureDir();
  LineChartFigure figure = QeTeChart();
  figure.width = 800;
  figure.height = 500;
  DrawLineChart(figure, dir / "qe_te.png");
  DrawLineChart(figure, dir / "qe_te_again.png");
  EXPECT_EQ(ReadBytes(dir / "qe_te.png"), ReadBytes(dir / "qe_te_again.png"));
  Png png(dir / "qe_te.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 800);
  EXPECT_EQ(png.height(), 500);
  EXPECT_EQ(png.Pixel(0, 0), 0xffffffu);
}

TEST(LineChartTest, BadInputIsRejected) {
  const auto dir = FigureDir();
  LineChartFigure figure = QeTeChart();
  figure.series[1].y.pop_back();
  EXPECT_THROW(DrawLineChart(figure, dir / "x.png"), InputError);
  figure = QeTeChart();
  figure.series[0].y[3] = NAN;
  EXPECT_THROW(DrawLineChart(figure, dir / "x.png"), InputError);
  figure.series.clear();
  EXPECT_THROW(DrawLineChart(figure, dir / "x.png"), InputError);
}

TEST(BarChartTest, BarsHaveSeriesColours) {
  const auto dir = FigureDir();
  BarChartFigure figure;
  figure.title = "one bar";
  figure.groups = {"a"};
  figure.series_names = {"only"};
  figure.values = {{10.0}};
  figure.y_min = 0.0;
  figure.y_max = 10.0;
  figure.value_labels = false;
  figure.width = 400;
  figure.height = 300;
  DrawBarChart(figure, dir / "bar.png");
  Png png(dir / "bar.png");
  ASSERT_TRUE(png.ok());
  // Plot area: x 80 .. 400 - legend - 34, y 50 .. 240; the single bar fills the middle.
  const int legend_and_margin = 400 - 80;
  (void)legend_and_margin;
  EXPECT_EQ(png.Pixel(130, 150), SeriesColor(0).ToHex());
  EXPECT_EQ(png.Pixel(1, 1), 0xffffffu);
  // An explicit series colour replaces the default one; a wrong count is rejected.
  figure.series_colors = {Rgb::FromHex(0x123456)};
  DrawBarChart(figure, dir / "bar_colored.png");
  EXPECT_EQ(Png(dir / "bar_colored.png").Pixel(130, 150), 0x123456u);
  figure.series_colors.push_back(Rgb::FromHex(0x654321));
  EXPECT_THROW(DrawBarChart(figure, dir / "x.png"), InputError);
}

TEST(BarChartTest, GroupedChartRendersDeterministically) {
  const auto dir = FigureDir();
  const BarChartFigure figure = ThroughputChart();
  DrawBarChart(figure, dir / "throughput.png");
  DrawBarChart(figure, dir / "throughput_again.png");
  EXPECT_EQ(ReadBytes(dir / "throughput.png"), ReadBytes(dir / "throughput_again.png"));
  Png png(dir / "throughput.png");
  EXPECT_EQ(png.width(), figure.width);
  EXPECT_EQ(png.height(), figure.height);
}

TEST(BarChartTest, BadInputIsRejected) {
  const auto dir = FigureDir();
  BarChartFigure figure = ThroughputChart();
  figure.values[1].pop_back();
  EXPECT_THROW(DrawBarChart(figure, dir / "x.png"), InputError);
  figure = ThroughputChart();
  figure.values.pop_back();
  EXPECT_THROW(DrawBarChart(figure, dir / "x.png"), InputError);
  figure = ThroughputChart();
  figure.groups.clear();
  EXPECT_THROW(DrawBarChart(figure, dir / "x.png"), InputError);
  figure = ThroughputChart();
  figure.values[0][0] = INFINITY;
  EXPECT_THROW(DrawBarChart(figure, dir / "x.png"), InputError);
}

}  // namespace
}  // namespace nicobench::report
