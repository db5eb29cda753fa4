#include "core/esn/ridge_readout.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>

#include "core/common/check.h"
#include "core/common/random.h"

namespace nicobench::esn {
namespace {

struct Problem {
  MatrixXf x;  // [samples x N]
  std::vector<int> labels;
  MatrixXd y;  // one-hot [samples x classes]
};

Problem MakeProblem(int samples, int units, int classes) {
  Rng rng(3, 0);
  Problem p;
  p.x.resize(samples, units);
  for (int i = 0; i < p.x.size(); ++i) p.x.data()[i] = static_cast<float>(rng.Normal());
  p.y = MatrixXd::Zero(samples, classes);
  for (int i = 0; i < samples; ++i) {
    p.labels.push_back(static_cast<int>(rng.UniformInt(classes)));
    p.y(i, p.labels.back()) = 1.0;
  }
  return p;
}

// Ridge = least squares on the augmented system [X; sqrt(lambda) I] w = [Y; 0], solved
// independently with Householder QR.
MatrixXd DirectRidge(const MatrixXd& x, const MatrixXd& y, double lambda) {
  const int n = static_cast<int>(x.cols());
  MatrixXd a(x.rows() + n, n);
  a << x, std::sqrt(lambda) * MatrixXd::Identity(n, n);
  MatrixXd b = MatrixXd::Zero(x.rows() + n, y.cols());
  b.topRows(x.rows()) = y;
  return a.householderQr().solve(b);
}

TEST(RidgeReadoutTest, MatchesDirectLeastSquaresWithoutBias) {
  const Problem p = MakeProblem(503, 12, 5);  // 503: not a multiple of the block size
  for (double lambda : {0.0, 1e-4, 10.0}) {
    const RidgeReadout r = FitRidge(p.x, p.labels, 5, /*bias=*/false, lambda);
    const MatrixXd ref = DirectRidge(p.x.cast<double>(), p.y, lambda);
    EXPECT_LT((r.w_out() - ref).cwiseAbs().maxCoeff(), 1e-10) << lambda;
  }
}

TEST(RidgeReadoutTest, BiasIsAConstantOneFeature) {
  const Problem p = MakeProblem(300, 8, 4);
  const RidgeReadout r = FitRidge(p.x, p.labels, 4, /*bias=*/true, 1e-3);
  MatrixXd x1(300, 9);
  x1 << p.x.cast<double>(), MatrixXd::Ones(300, 1);
  EXPECT_EQ(r.w_out().rows(), 9);
  EXPECT_LT((r.w_out() - DirectRidge(x1, p.y, 1e-3)).cwiseAbs().maxCoeff(), 1e-10);
}

// Continuous vector targets (the prediction readout), with and without bias, against the
// QR solve; a label sample and its one-hot target row accumulate the same X^T Y.
TEST(RidgeReadoutTest, VectorTargetsMatchDirectLeastSquares) {
  const Problem p = MakeProblem(611, 10, 2);
  Rng rng(4, 0);
  MatrixXf y(611, 6);
  for (int i = 0; i < y.size(); ++i) y.data()[i] = static_cast<float>(rng.Normal());
  for (bool bias : {false, true}) {
    MatrixXd x = p.x.cast<double>();
    if (bias) {
      x.conservativeResize(Eigen::NoChange, 11);
      x.col(10).setOnes();
    }
    const RidgeReadout r = FitRidgeVector(p.x, y, bias, 0.5);
    EXPECT_LT((r.w_out() - DirectRidge(x, y.cast<double>(), 0.5)).cwiseAbs().maxCoeff(), 1e-10);
  }
  RidgeAccumulator labels(10, 2, true, 5), targets(10, 2, true, 5);
  const MatrixXf xt = p.x.transpose();
  for (int i = 0; i < 23; ++i) {
    labels.Add(xt.col(i).data(), p.labels[i]);
    const float one_hot[2] = {p.labels[i] == 0 ? 1.0f : 0.0f, p.labels[i] == 1 ? 1.0f : 0.0f};
    if (i % 2 == 0) {
      targets.AddTarget(xt.col(i).data(), one_hot);
    } else {
      targets.Add(xt.col(i).data(), p.labels[i]);  // mixed in one block
    }
  }
  labels.Flush();
  targets.Flush();
  EXPECT_LT((labels.xty() - targets.xty()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(RidgeReadoutTest, MergedAccumulatorsEqualOne) {
  const Problem p = MakeProblem(200, 6, 3);
  const MatrixXf xt = p.x.transpose();
  // Split at a block boundary (block 20): the float blocks of kMixed are then the same.
  for (XtxPrecision precision : {XtxPrecision::kDouble, XtxPrecision::kMixed}) {
    RidgeAccumulator whole(6, 3, true, 20, precision), first(6, 3, true, 20, precision),
        second(6, 3, true, 20, precision);
    for (int i = 0; i < 200; ++i) {
      whole.Add(xt.col(i).data(), p.labels[i]);
      (i < 80 ? first : second).Add(xt.col(i).data(), p.labels[i]);
    }
    first.Merge(second);
    whole.Flush();
    EXPECT_EQ(first.samples(), 200);
    EXPECT_LT((MatrixXd(first.xtx_lower().triangularView<Eigen::Lower>()) -
               MatrixXd(whole.xtx_lower().triangularView<Eigen::Lower>()))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-9);
    EXPECT_LT((first.xty() - whole.xty()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// Mixed precision: X^T X within the float bound of each block (block x 2^-24 x the block's
// sum |x_i x_j|, summed over blocks) of the double accumulation; X^T Y identical.
TEST(RidgeReadoutTest, MixedPrecisionIsWithinTheFloatBoundOfDouble) {
  const int samples = 1000, units = 37, block = 256;
  const Problem p = MakeProblem(samples, units, 5);
  const MatrixXf xt = p.x.transpose();
  RidgeAccumulator mixed(units, 5, true, block, XtxPrecision::kMixed);
  RidgeAccumulator exact(units, 5, true, block, XtxPrecision::kDouble);
  for (int i = 0; i < samples; ++i) {
    mixed.Add(xt.col(i).data(), p.labels[i]);
    exact.Add(xt.col(i).data(), p.labels[i]);
  }
  mixed.Flush();
  exact.Flush();
  MatrixXd x1(samples, units + 1);
  x1 << p.x.cast<double>(), MatrixXd::Ones(samples, 1);
  const MatrixXd bound = block * std::ldexp(1.0, -24) * x1.cwiseAbs().transpose() * x1.cwiseAbs();
  const MatrixXd lm = mixed.xtx_lower().triangularView<Eigen::Lower>();
  const MatrixXd le = exact.xtx_lower().triangularView<Eigen::Lower>();
  const MatrixXd lb = bound.triangularView<Eigen::Lower>();
  EXPECT_TRUE(((lm - le).cwiseAbs().array() <= lb.array() + 1e-9).all());
  EXPECT_GT((lm - le).cwiseAbs().maxCoeff(), 0.0);  // the float path is really taken
  EXPECT_EQ(mixed.xty(), exact.xty());
  const MatrixXd w_mixed = SolveRidge(mixed, 1e-2).w_out();
  const MatrixXd w_exact = SolveRidge(exact, 1e-2).w_out();
  EXPECT_LT((w_mixed - w_exact).cwiseAbs().maxCoeff(), 1e-5 * w_exact.cwiseAbs().maxCoeff());
}

// Eq. 5 on state columns equals the argmax of the double scores.
TEST(RidgeReadoutTest, PredictIsArgmaxOfScores) {
  const int units = 13, padded = 16;
  const Problem p = MakeProblem(400, units, 27);
  const RidgeReadout r = FitRidge(p.x, p.labels, 27, true, 1e-2);
  MatrixXf z = MatrixXf::Zero(padded + 8, 50);
  for (int j = 0; j < 50; ++j) {
    z.col(j).head(units) = p.x.row(j).transpose();
    z(padded, j) = 1.0f;
  }
  MatrixXf scores(r.padded_classes(), 50);
  std::vector<int> labels(50);
  r.Predict(z.data(), padded + 8, 50, scores.data(), labels.data());
  for (int j = 0; j < 50; ++j) {
    VectorXd x1(units + 1);
    x1 << p.x.row(j).transpose().cast<double>(), 1.0;
    const VectorXd s = r.w_out().transpose() * x1;
    Eigen::Index best;
    s.maxCoeff(&best);
    EXPECT_EQ(labels[j], best) << j;
  }
}

TEST(RidgeReadoutTest, RejectsNegativeLambdaAndEmptyData) {
  RidgeAccumulator empty(4, 3, true);
  EXPECT_THROW(SolveRidge(empty, 1e-4), InputError);
  const Problem p = MakeProblem(20, 4, 3);
  EXPECT_THROW(FitRidge(p.x, p.labels, 3, true, -1.0), InputError);
}

}  // namespace
}  // namespace nicobench::esn
