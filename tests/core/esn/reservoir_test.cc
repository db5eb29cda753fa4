#include "core/esn/reservoir.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/common/check.h"

namespace nicobench::esn {
namespace {

double FullSolverRadius(const MatrixXd& m) {
  Eigen::EigenSolver<MatrixXd> solver(m, false);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

ReservoirConfig Config(int units, double rho, double connectivity) {
  ReservoirConfig c;
  c.units = units;
  c.spectral_radius = rho;
  c.connectivity = connectivity;
  c.seed = 11;
  return c;
}

// The stored (float) W_res has spectral radius rho to 1e-6, checked with an independent
// full eigen-decomposition, for dense and sparse, small (EigenSolver) and large (Arnoldi).
TEST(ReservoirTest, ScaledMatrixHasRequestedSpectralRadius) {
  for (auto [units, rho, connectivity] : {std::tuple{30, 0.99, 0.1}, std::tuple{100, 0.9, 1.0},
                                          std::tuple{300, 0.99, 0.1}, std::tuple{300, 0.8, 0.5}}) {
    const Reservoir r = Reservoir::Create(Config(units, rho, connectivity), 5);
    EXPECT_NEAR(FullSolverRadius(r.w_res().cast<double>()), rho, 1e-6) << units;
  }
}

TEST(ReservoirTest, ArnoldiRadiusAgreesWithFullSolver) {
  const MatrixXd w = MakeReservoirMatrix(Config(200, 1.0, 0.2));
  // Unscale by a known factor: the Arnoldi and full solvers see the same matrix.
  const MatrixXd m = 3.7 * w;
  EXPECT_NEAR(SpectralRadius(m), FullSolverRadius(m), 1e-9);
}

TEST(ReservoirTest, ConnectivityControlsNonzeroShare) {
  const MatrixXd w = MakeReservoirMatrix(Config(200, 0.9, 0.1));
  const double share = (w.array() != 0.0).cast<double>().mean();
  EXPECT_NEAR(share, 0.1, 0.01);
  const MatrixXd dense = MakeReservoirMatrix(Config(50, 0.9, 1.0));
  EXPECT_TRUE((dense.array() != 0.0).all());
}

TEST(ReservoirTest, WeightsAreSeededAndSharedAcrossInputDims) {
  ReservoirConfig c = Config(40, 0.9, 0.3);
  const Reservoir a = Reservoir::Create(c, 22), b = Reservoir::Create(c, 31);
  EXPECT_EQ(a.w_res(), b.w_res());
  EXPECT_EQ(a.w_in(), b.w_in().leftCols(22));  // contexts extend W_in, never redraw it
  EXPECT_TRUE((a.w_in().array().abs() <= c.input_scaling).all());
  c.run_index = 1;
  EXPECT_NE(Reservoir::Create(c, 22).w_res(), a.w_res());
  c.run_index = 0;
  c.seed = 12;
  EXPECT_NE(Reservoir::Create(c, 22).w_res(), a.w_res());
}

// One step against Eqs. 2-3 evaluated directly in double.
TEST(ReservoirTest, StepFollowsLeakyTanhUpdate) {
  ReservoirConfig c = Config(37, 0.95, 0.5);
  c.leak = 0.3;
  const Reservoir r = Reservoir::Create(c, 6);
  ReservoirState state(r);
  VectorXd x = VectorXd::Zero(37);
  const MatrixXd w_res = r.w_res().cast<double>(), w_in = r.w_in().cast<double>();
  for (int t = 0; t < 20; ++t) {
    VectorXf u(6);
    for (int k = 0; k < 6; ++k) u[k] = std::sin(0.3f * t + k);
    state.Step(u);
    const VectorXd pre = w_res * x + w_in * u.cast<double>();
    x = (1.0 - c.leak) * x + c.leak * pre.array().tanh().matrix();
    EXPECT_LT((state.x().cast<double>() - x).cwiseAbs().maxCoeff(), 1e-5) << "step " << t;
  }
  state.Reset();
  EXPECT_TRUE(state.x().isZero(0.0f));
}

TEST(ReservoirTest, BadConfigIsRejectedNamingTheField) {
  ReservoirConfig c = Config(10, 0.9, 0.5);
  c.leak = 1.5;
  EXPECT_THROW(
      {
        try {
          Reservoir::Create(c, 3);
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("reservoir.leak"), std::string::npos);
          throw;
        }
      },
      InputError);
  c = Config(0, 0.9, 0.5);
  EXPECT_THROW(Reservoir::Create(c, 3), InputError);
  c = Config(10, 0.9, 0.0);
  EXPECT_THROW(Reservoir::Create(c, 3), InputError);
  EXPECT_THROW(Reservoir::Create(Config(10, 0.9, 0.5), 0), InputError);
  EXPECT_THROW(Reservoir(Config(10, 0.9, 0.5), MatrixXf::Zero(9, 9), MatrixXf::Zero(10, 2)),
               InputError);
}

}  // namespace
}  // namespace nicobench::esn
