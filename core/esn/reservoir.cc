#include "core/esn/reservoir.h"

#include <Spectra/GenEigsSolver.h>
#include <Spectra/MatOp/DenseGenMatProd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/common/check.h"
#include "core/common/random.h"
#include "core/esn/fixed_order_product.h"

namespace nicobench::esn {
namespace {

constexpr int RoundUp8(int n) { return (n + 7) / 8 * 8; }

bool Aligned32(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % 32 == 0; }

Rng WeightRng(const ReservoirConfig& config, int part) {
  return Rng(ReservoirKey(config.seed, config.run_index),
             static_cast<std::uint64_t>(Stream::kReservoir) + static_cast<std::uint64_t>(part));
}

}  // namespace

std::uint64_t ReservoirKey(std::uint64_t seed, std::uint64_t run_index) {
  return Rng(seed, Stream::kReservoir).DeriveSeed(run_index);
}

double SpectralRadius(ConstRef<MatrixXd> m) {
  NB_DEMAND(m.rows() == m.cols() && m.rows() > 0);
  const int n = static_cast<int>(m.rows());
  // Arnoldi (implicitly restarted) for a few largest-magnitude eigenvalues: ~10x faster
  // than a full Hessenberg-QR at N = 1000. Small matrices go straight to the full solver.
  if (n >= 60) {
    const MatrixXd dense = m;
    Spectra::DenseGenMatProd<double> op(dense);
    const int nev = 6;
    const int ncv = std::min(n, 40);
    Spectra::GenEigsSolver<Spectra::DenseGenMatProd<double>> solver(op, nev, ncv);
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, 5000, 1e-12);
    if (solver.info() == Spectra::CompInfo::Successful) {
      return solver.eigenvalues().cwiseAbs().maxCoeff();
    }
  }
  Eigen::EigenSolver<MatrixXd> solver(m, /*computeEigenvectors=*/false);
  NB_DEMAND(solver.info() == Eigen::Success);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

MatrixXd MakeReservoirMatrix(const ReservoirConfig& config, double* unscaled_radius) {
  ValidateReservoirConfig(config);
  const int n = config.units;
  Rng rng = WeightRng(config, 0);
  MatrixXd w = MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      // Two draws per entry whatever the outcome, so the pattern and values stay aligned.
      const double keep = rng.Uniform();
      const double value = rng.Uniform(-1.0, 1.0);
      if (keep < config.connectivity) w(i, j) = value;
    }
  }
  const double radius = SpectralRadius(w);
  // A nilpotent draw (possible for tiny sparse matrices) cannot be scaled to rho.
  NB_THROW_UNLESS(radius > 1e-12, "reservoir: the drawn W_res (units "
                                      << n << ", connectivity " << config.connectivity
                                      << ") has spectral radius 0; raise connectivity");
  if (unscaled_radius != nullptr) *unscaled_radius = radius;
  return w * (config.spectral_radius / radius);
}

MatrixXf MakeInputMatrix(const ReservoirConfig& config, int input_dims) {
  ValidateReservoirConfig(config);
  NB_THROW_UNLESS(input_dims >= 1, "reservoir: input dims: expected >= 1, got " << input_dims);
  Rng rng = WeightRng(config, 1);
  MatrixXf w(config.units, input_dims);
  for (int j = 0; j < input_dims; ++j) {
    for (int i = 0; i < config.units; ++i) {
      w(i, j) = static_cast<float>(rng.Uniform(-config.input_scaling, config.input_scaling));
    }
  }
  return w;
}

Reservoir Reservoir::Create(const ReservoirConfig& config, int input_dims) {
  const MatrixXf w_res = MakeReservoirMatrix(config).cast<float>();
  return Reservoir(config, w_res, MakeInputMatrix(config, input_dims));
}

Reservoir::Reservoir(const ReservoirConfig& config, const MatrixXf& w_res, const MatrixXf& w_in)
    : config_(config),
      units_(config.units),
      input_dims_(static_cast<int>(w_in.cols())),
      padded_units_(RoundUp8(config.units)) {
  ValidateReservoirConfig(config);
  NB_THROW_UNLESS(w_res.rows() == units_ && w_res.cols() == units_,
                  "reservoir: W_res: expected " << units_ << " x " << units_ << ", got "
                                                << w_res.rows() << " x " << w_res.cols());
  NB_THROW_UNLESS(w_in.rows() == units_ && input_dims_ >= 1,
                  "reservoir: W_in: expected " << units_ << " x D (D >= 1), got " << w_in.rows()
                                               << " x " << w_in.cols());
  column_stride_ = RoundUp8(column_rows());
  packed_ = MatrixXf::Zero(padded_units_, column_rows());
  packed_.topLeftCorner(units_, units_) = w_res;
  packed_.block(0, input_row(), units_, input_dims_) = w_in;
  sparse_ = ToCsr(packed_.data(), padded_units_, padded_units_, column_rows());
  use_sparse_ = sparse_.nonzeros() < 0.5 * static_cast<double>(packed_.size());
}

int Reservoir::workspace_floats(int n) const {
  return padded_units_ * n + CsrProductWorkspace(sparse_, n);
}

MatrixXf Reservoir::w_res() const { return packed_.topLeftCorner(units_, units_); }

MatrixXf Reservoir::w_in() const { return packed_.block(0, input_row(), units_, input_dims_); }

void Reservoir::ResetColumns(float* z, int n) const {
  for (int j = 0; j < n; ++j) {
    float* col = z + static_cast<long>(j) * column_stride_;
    std::fill(col, col + column_stride_, 0.0f);
    col[bias_row()] = 1.0f;
  }
}

void Reservoir::AdvanceColumns(float* z, int n, float* workspace) const {
  NB_DEMAND(Aligned32(z) && Aligned32(workspace));
  float* pre = workspace;
  if (use_sparse_ && n >= 8) {
    CsrProduct(sparse_, z, column_stride_, pre, padded_units_, n,
               workspace + static_cast<long>(padded_units_) * n);
  } else {
    FixedOrderProduct(packed_.data(), padded_units_, z, column_stride_, pre, padded_units_,
                      padded_units_, column_rows(), n);
  }
  const float keep = static_cast<float>(1.0 - config_.leak);
  const float leak = static_cast<float>(config_.leak);
  for (int j = 0; j < n; ++j) {
    // Aligned maps whose size is a multiple of 8: Eigen evaluates every element with the
    // same packet tanh, so the bits do not depend on which column this is.
    Eigen::Map<VectorXf, Eigen::Aligned32> x(z + static_cast<long>(j) * column_stride_,
                                             padded_units_);
    Eigen::Map<const VectorXf, Eigen::Aligned32> p(pre + static_cast<long>(j) * padded_units_,
                                                   padded_units_);
    x = keep * x + leak * p.array().tanh().matrix();  // Eq. 3 with Eq. 2 inside
  }
}

ReservoirState::ReservoirState(const Reservoir& reservoir)
    : reservoir_(&reservoir), column_(reservoir.column_stride()), pre_(reservoir.padded_units()) {
  Reset();
}

void ReservoirState::Reset() { reservoir_->ResetColumns(column_.data(), 1); }

void ReservoirState::Step(ConstRef<VectorXf> u) {
  NB_DEMAND(u.size() == reservoir_->input_dims());
  column_.segment(reservoir_->input_row(), reservoir_->input_dims()) = u;
  reservoir_->AdvanceColumns(column_.data(), 1, pre_.data());
}

}  // namespace nicobench::esn
