// The Echo State Network reservoir of the paper's Eqs. 2-3: fixed random weights
// (immutable, shared by all threads) and the per-trial state (a small mutable workspace).
//
//   x~(t) = tanh(W_res x(t-1) + W_in u(t))          (Eq. 2)
//   x(t)  = (1 - alpha) x(t-1) + alpha x~(t)        (Eq. 3)
//
// Weights: W_res [N x N] has each entry nonzero with probability `connectivity`, nonzero
// values uniform in [-1, 1], then scaled so that its spectral radius (largest |eigenvalue|
// of the non-symmetric matrix, computed with Spectra's Arnoldi solver, or Eigen's
// EigenSolver for N < 60 or if Arnoldi does not converge) equals rho. W_in [N x D] is
// dense, uniform in [-input_scaling, input_scaling]. Both come from
// Rng(ReservoirKey(seed, run_index), Stream::kReservoir + part): W_res from part 0, W_in
// from part 1, drawn column by column, so runs that differ only in their input dimension
// (the four contexts) share W_res and the leading columns of W_in.
//
// Arithmetic: float weights and states; every product runs through FixedOrderProduct, so a
// state column has identical bits whether a trial is stepped alone or in a lockstep batch.
//
// Workspace layout ("state column", K = padded_units + 8 + D rows, leading dimension
// column_stride()): rows [0, Np) hold x (rows >= N stay 0), row Np holds the constant 1
// that the readout's bias uses, rows (Np, Np + 8) are 0, rows [Np + 8, Np + 8 + D) hold
// u(t). Np = N rounded up to a multiple of 8.
#pragma once

#include <cstdint>

#include "core/common/eigen_types.h"
#include "core/esn/fixed_order_product.h"
#include "core/esn/reservoir_config.h"

namespace nicobench::esn {

// The seed of the Rng that draws a run's weights: Rng(seed, kReservoir).DeriveSeed(run_index).
std::uint64_t ReservoirKey(std::uint64_t seed, std::uint64_t run_index);

// Largest |eigenvalue| of a square matrix (non-symmetric in general), in double.
// @pre m is square and non-empty. @throws InternalError if no solver converges.
double SpectralRadius(ConstRef<MatrixXd> m);

// A W_res of config.units x config.units drawn and scaled as described above, in double
// (the caller rounds to float). `unscaled_radius` receives the radius before scaling.
MatrixXd MakeReservoirMatrix(const ReservoirConfig& config, double* unscaled_radius = nullptr);

// W_in [units x input_dims] as described above.
MatrixXf MakeInputMatrix(const ReservoirConfig& config, int input_dims);

class Reservoir {
 public:
  // Draws W_res and W_in from the config. @throws InputError on a bad config or dims < 1.
  static Reservoir Create(const ReservoirConfig& config, int input_dims);
  // From given weights (W_res shared between contexts of one run, or loaded from a file).
  // @pre w_res is [N x N], w_in is [N x D], N == config.units.
  Reservoir(const ReservoirConfig& config, const MatrixXf& w_res, const MatrixXf& w_in);

  const ReservoirConfig& config() const { return config_; }
  int units() const { return units_; }
  int input_dims() const { return input_dims_; }
  double leak() const { return config_.leak; }
  // The unpadded weights, float.
  MatrixXf w_res() const;
  MatrixXf w_in() const;

  // Layout of a state column (see the file comment).
  int padded_units() const { return padded_units_; }
  int bias_row() const { return padded_units_; }
  int input_row() const { return padded_units_ + 8; }
  int column_rows() const { return padded_units_ + 8 + input_dims_; }
  int column_stride() const { return column_stride_; }

  // Writes the zero state, the bias 1 and zero inputs into n state columns.
  void ResetColumns(float* z, int n) const;
  // One step of Eqs. 2-3 for n state columns whose input rows already hold u(t):
  // x <- (1 - alpha) x + alpha tanh(W_res x + W_in u). `workspace` holds at least
  // workspace_floats(n) floats. @pre z and workspace are 32-byte aligned.
  // Batches (n >= 8) of a sparse W_res use the CSR product (zeros skipped), single columns
  // the dense one; both give the same bits (see fixed_order_product.h).
  void AdvanceColumns(float* z, int n, float* workspace) const;
  int workspace_floats(int n) const;

 private:
  ReservoirConfig config_;
  int units_;
  int input_dims_;
  int padded_units_;
  int column_stride_;
  // [padded_units x column_rows]: [W_res | 0 (bias slot) | W_in], zero-padded rows.
  MatrixXf packed_;
  CsrMatrix sparse_;  // packed_ without its zeros
  bool use_sparse_;   // nonzero share < 0.5
};

// The state of one trial's reservoir, for stepping one trial online.
class ReservoirState {
 public:
  explicit ReservoirState(const Reservoir& reservoir);
  // x = 0 (the start of a trial).
  void Reset();
  // One step with input u [D]. @pre u.size() == input_dims.
  void Step(ConstRef<VectorXf> u);
  // x(t) [N].
  Eigen::Map<const VectorXf> x() const { return {column_.data(), reservoir_->units()}; }
  // The whole state column (x, bias, u), for the readout.
  const float* column() const { return column_.data(); }

 private:
  const Reservoir* reservoir_;
  VectorXf column_;
  VectorXf pre_;
};

}  // namespace nicobench::esn
