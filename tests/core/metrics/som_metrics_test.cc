#include "core/metrics/som_metrics.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/common/check.h"

namespace nicobench::metrics {
namespace {

// A hand-made assignment on a 2x2 map (neuron 2 dead):
//   neuron 0: phases 2, 2, 5      -> dominant 2, purity 2/3
//   neuron 1: phases 1, 1         -> dominant 1, purity 1
//   neuron 3: phases 4, 0         -> tie, dominant 0 (lowest), purity 1/2
const std::vector<int> kBmu = {0, 0, 1, 3, 0, 1, 3};
const std::vector<int> kPhase = {2, 2, 1, 4, 5, 1, 0};

TEST(SomMetricsTest, ActiveFractionCountsNeuronsWithSamples) {
  EXPECT_DOUBLE_EQ(ActiveFraction(kBmu, 4), 0.75);
  EXPECT_DOUBLE_EQ(ActiveFraction(kBmu, 10), 0.3);
  EXPECT_EQ(BmuHitCounts(kBmu, 4), (VectorXi(4) << 3, 2, 0, 2).finished());
}

TEST(SomMetricsTest, PurityMatchesHandComputedValues) {
  const Eigen::MatrixXi counts = NeuronLabelCounts(kBmu, kPhase, 4, 6);
  EXPECT_EQ(counts(0, 2), 2);
  EXPECT_EQ(counts(0, 5), 1);
  EXPECT_EQ(counts.sum(), 7);
  const DominantLabels dominant = DominantLabelsOf(counts);
  EXPECT_EQ(dominant.label, (VectorXi(4) << 2, 1, -1, 0).finished());
  EXPECT_DOUBLE_EQ(dominant.purity(0), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(dominant.purity(1), 1.0);
  EXPECT_DOUBLE_EQ(dominant.purity(2), -1.0);
  EXPECT_DOUBLE_EQ(dominant.purity(3), 0.5);
  // Unweighted mean over the 3 active neurons.
  EXPECT_DOUBLE_EQ(MeanPurity(counts), (2.0 / 3.0 + 1.0 + 0.5) / 3.0);
}

TEST(SomMetricsTest, QuantizationErrorIsTheMeanDistance) {
  som::BmuResult bmus;
  bmus.bmu = VectorXi::Zero(4);
  bmus.distance = (VectorXf(4) << 1, 2, 3, 6).finished();
  EXPECT_DOUBLE_EQ(QuantizationError(bmus), 3.0);
  EXPECT_DOUBLE_EQ(QuantizationError(som::BmuResult{}), 0.0);
}

TEST(SomMetricsTest, TopographicErrorOnRectangularAndHexagonalGrids) {
  som::BmuResult bmus;
  bmus.bmu = (VectorXi(4) << 0, 0, 4, 8).finished();
  bmus.second = (VectorXi(4) << 1, 2, 8, 6).finished();
  // 3x3 rectangular: 0-1 adjacent, 0-2 not, 4-8 diagonal (adjacent), 8-6 not.
  EXPECT_DOUBLE_EQ(TopographicError(som::SomGrid(3, 3), bmus), 0.5);
  // 3x3 hexagonal: 4 (row 1, odd) neighbours 0? no: its upper neighbours are 1 and 2;
  // it does neighbour 8 (row 2, col 2).
  bmus.bmu = (VectorXi(3) << 4, 4, 4).finished();
  bmus.second = (VectorXi(3) << 0, 2, 8).finished();
  EXPECT_NEAR(TopographicError(som::SomGrid(3, 3, som::Topology::kHexagonal), bmus), 1.0 / 3.0,
              1e-15);
  bmus.second.resize(0);
  EXPECT_THROW(TopographicError(som::SomGrid(3, 3), bmus), InputError);
}

TEST(SomMetricsTest, UMatrixIsTheMeanDistanceToGridNeighbours) {
  MatrixXf codebook(1, 3);
  codebook << 0, 1, 3;
  const som::SomMap map(som::SomGrid(1, 3), codebook);
  const VectorXf u = UMatrix(map);
  EXPECT_FLOAT_EQ(u(0), 1.0f);
  EXPECT_FLOAT_EQ(u(1), 1.5f);
  EXPECT_FLOAT_EQ(u(2), 2.0f);
  // 2x2 rectangular: every neuron neighbours the other three.
  MatrixXf square(2, 4);
  square << 0, 1, 0, 1, 0, 0, 1, 1;
  const VectorXf v = UMatrix(som::SomMap(som::SomGrid(2, 2), square));
  EXPECT_NEAR(v(0), (1 + 1 + std::sqrt(2.0)) / 3, 1e-6);
}

TEST(SomMetricsTest, EvaluateSomCombinesEverything) {
  MatrixXf codebook(1, 4);
  codebook << 0, 10, 20, 30;
  const som::SomMap map(som::SomGrid(1, 4), codebook);
  MatrixXf x(1, 5);
  x << 1, -1, 11, 29, 31;
  const std::vector<int> phase = {3, 3, 1, 2, 0};
  const std::vector<int> action = {0, 1, 1, 1, 1};
  const std::vector<int> grasp = {0, 0, 0, 0, 0};
  const SomReport report = EvaluateSom(map, x, SampleLabels{phase, action, grasp}, Parallelism(1));
  EXPECT_EQ(report.active_neurons, 3);
  EXPECT_DOUBLE_EQ(report.active, 0.75);
  EXPECT_DOUBLE_EQ(report.phase_purity, (1.0 + 1.0 + 0.5) / 3);
  EXPECT_DOUBLE_EQ(report.action_purity, (0.5 + 1.0 + 1.0) / 3);
  EXPECT_DOUBLE_EQ(report.grasp_purity, 1.0);
  EXPECT_DOUBLE_EQ(report.quantization_error, 1.0);
  EXPECT_EQ(report.dominant_phase.label(2), -1);
  EXPECT_EQ(report.phase_counts.rows(), 4);
  EXPECT_EQ(report.phase_counts.cols(), 27);
  EXPECT_EQ(report.u_matrix.size(), 4);
}

TEST(SomMetricsTest, BadLabelsAreInputErrors) {
  EXPECT_THROW(NeuronLabelCounts(kBmu, std::vector<int>{1, 2}, 4, 6), InputError);
  EXPECT_THROW(NeuronLabelCounts(kBmu, kPhase, 4, 5), InputError);  // label 5 >= 5
  EXPECT_THROW(NeuronLabelCounts(kBmu, kPhase, 3, 6), InputError);  // bmu 3 >= 3
  EXPECT_THROW(ActiveFraction(kBmu, 0), InputError);
}

}  // namespace
}  // namespace nicobench::metrics
