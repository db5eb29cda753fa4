#include "bench/report/figures_dendrogram.h"

#include <gtest/gtest.h>

#include <set>

#include "core/common/check.h"
#include "tests/bench/report/figure_test_util.h"
#include "tests/bench/report/synthetic_figures.h"

namespace nicobench::report {
namespace {

using testing::FigureDir;
using testing::Png;
using testing::ReadBytes;

// Four leaves: (0,1) at 0.2, (2,3) at 0.5, both at 1.0.
MatrixXd FourLeafLinkage() {
  MatrixXd z(3, 4);
  z << 0, 1, 0.2, 2,  //
      2, 3, 0.5, 2,   //
      4, 5, 1.0, 4;
  return z;
}

std::vector<std::string> Labels(int n) {
  std::vector<std::string> labels;
  for (int i = 0; i < n; ++i) labels.push_back("feature_" + std::to_string(i));
  return labels;
}

TEST(DendrogramTest, CutMatchesFclusterDistanceCriterion) {
  const MatrixXd z = FourLeafLinkage();
  EXPECT_EQ(CutLinkage(z, 0.1), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(CutLinkage(z, 0.2), (std::vector<int>{0, 0, 1, 2}));  // <= tau merges
  EXPECT_EQ(CutLinkage(z, 0.7), (std::vector<int>{0, 0, 1, 1}));
  EXPECT_EQ(CutLinkage(z, 1.0), (std::vector<int>{0, 0, 0, 0}));
}

TEST(DendrogramTest, LeafOrderIsLeftChildFirst) {
  MatrixXd z(3, 4);
  z << 2, 3, 0.1, 2,  //
      0, 4, 0.3, 3,   //
      1, 5, 0.9, 4;
  EXPECT_EQ(DendrogramLeafOrder(z), (std::vector<int>{1, 0, 2, 3}));
}

TEST(DendrogramTest, SyntheticLinkageCutGivesContiguousClusters) {
  const MatrixXd z = testing::SyntheticLinkage(57, 1);
  const std::vector<int> clusters = CutLinkage(z, 0.7);
  const std::vector<int> order = DendrogramLeafOrder(z);
  // Along the leaf order cluster ids never go back: each cluster is one block.
  for (std::size_t i = 1; i < order.size(); ++i) {
    EXPECT_GE(clusters[order[i]], clusters[order[i - 1]]);
    EXPECT_LE(clusters[order[i]], clusters[order[i - 1]] + 1);
  }
  EXPECT_EQ(std::set<int>(order.begin(), order.end()).size(), 57u);
}

TEST(DendrogramTest, RendersRequestedSizeWithWhiteBackground) {
  const auto dir = FigureDir();
  DendrogramFigure figure;
  figure.linkage = testing::SyntheticLinkage(57, 1);
  figure.leaf_labels = Labels(57);
  figure.selected.assign(57, false);
  for (int i = 0; i < 57; i += 3) figure.selected[i] = true;
  DrawDendrogram(figure, dir / "dendrogram.png");
  Png png(dir / "dendrogram.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), figure.width);
  EXPECT_EQ(png.height(), figure.height);
  EXPECT_EQ(png.Pixel(1, 1), 0xffffffu);
  EXPECT_EQ(png.Pixel(figure.width - 2, figure.height - 2), 0xffffffu);
}

TEST(DendrogramTest, SameInputSameBytes) {
  const auto dir = FigureDir();
  DendrogramFigure figure;
  figure.linkage = FourLeafLinkage();
  figure.leaf_labels = Labels(4);
  figure.width = 400;
  figure.height = 300;
  DrawDendrogram(figure, dir / "a.png");
  DrawDendrogram(figure, dir / "b.png");
  EXPECT_EQ(ReadBytes(dir / "a.png"), ReadBytes(dir / "b.png"));
  EXPECT_GT(ReadBytes(dir / "a.png").size(), 1000u);
}

TEST(DendrogramTest, MalformedLinkageIsRejected) {
  const auto dir = FigureDir();
  DendrogramFigure figure;
  figure.leaf_labels = Labels(4);
  figure.linkage = MatrixXd::Zero(3, 3);  // wrong column count
  EXPECT_THROW(DrawDendrogram(figure, dir / "x.png"), InputError);
  figure.linkage = MatrixXd::Zero(2, 4);  // wrong row count
  EXPECT_THROW(DrawDendrogram(figure, dir / "x.png"), InputError);
  figure.linkage = FourLeafLinkage();
  figure.linkage(1, 0) = 6;  // refers to a cluster not formed yet
  EXPECT_THROW(DrawDendrogram(figure, dir / "x.png"), InputError);
  figure.linkage = FourLeafLinkage();
  figure.linkage(2, 3) = 3;  // wrong size
  EXPECT_THROW(DrawDendrogram(figure, dir / "x.png"), InputError);
  figure.linkage = FourLeafLinkage();
  figure.linkage(1, 0) = 1;  // leaf 1 merged twice
  EXPECT_THROW(DrawDendrogram(figure, dir / "x.png"), InputError);
  figure.linkage = FourLeafLinkage();
  figure.leaf_labels = Labels(5);  // label count does not match
  EXPECT_THROW(DrawDendrogram(figure, dir / "x.png"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
  try {
    ValidateLinkage(MatrixXd::Zero(3, 3), 4);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 3 x 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nicobench::report
