// The readout of the paper's Eqs. 4-5: ridge regression on reservoir states with one-hot
// phase targets, accumulated and solved in double precision, and the online argmax.
//
//   W_out = (X^T X + lambda I)^-1 X^T Y           (Eq. 4)
//   phase(t) = argmax_k [W_out^T x(t)]_k          (Eq. 5)
//
// Bias: with `bias` (the default, recommended) every sample is x(t) extended by a constant
// 1, so W_out has N + 1 rows and the last one is the bias; lambda regularises it like the
// other weights (Eq. 4 applied to the extended state). Without it, exactly Eq. 4 on x(t).
//
// X^T X is never formed from a stored X: samples are buffered in blocks of columns and
// added block by block; X^T Y by adding each sample to its class column (one-hot labels,
// in double) or, for vector targets, by one double GEMM per block.
// Two precisions for X^T X (XtxPrecision):
//   kMixed (default): each block's products are summed in float by the fixed-order Gram
//     kernel (AddGramLower: one FMA chain per element over the block's samples), and the
//     block sums are added in double. Twice the float lanes of a double SYRK; the error
//     per element is at most ~block x 2^-24 x sum |x_i x_j| over a block, against
//     double's ~2^-53 (the PRAs it gives are in core/esn/README.md).
//   kDouble: samples widened to double, Eigen's selfadjointView<Lower>().rankUpdate.
// Accumulators are merged in a fixed order by the caller, so results do
// not depend on the thread count. Scores for Eq. 5 use a float copy of W_out and the
// fixed-order product, so an online step and a batched step give the same argmax.
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/eigen_types.h"

namespace nicobench::esn {

enum class XtxPrecision { kMixed, kDouble };

class RidgeAccumulator {
 public:
  // @param units  N; features = N + (bias ? 1 : 0). @param block  samples per block update.
  RidgeAccumulator(int units, int classes, bool bias, int block = 256,
                   XtxPrecision precision = XtxPrecision::kMixed);

  // Adds one sample: x [units] (float) with class `label` in [0, classes).
  void Add(const float* x, int label);
  // Adds one sample with a continuous target row y [classes] (regression onto vectors).
  void AddTarget(const float* x, const float* y);
  // Adds the pending block. Called by Merge and Solve; call before reading xtx().
  void Flush();
  // this += other (both flushed first). @pre same shape.
  void Merge(RidgeAccumulator& other);
  // Back to no samples (the same state as a new accumulator of this shape, memory kept).
  void Reset();
  // An accumulator holding given sums (normal equations assembled elsewhere), for
  // SolveRidge. @pre xtx_lower is [features x features] (lower triangle read), xty is
  // [features x classes], features = units + bias.
  static RidgeAccumulator FromSums(int units, bool bias, MatrixXd xtx_lower, MatrixXd xty,
                                   std::int64_t samples, XtxPrecision precision);

  int units() const { return units_; }
  int classes() const { return classes_; }
  bool bias() const { return bias_; }
  XtxPrecision precision() const { return precision_; }
  int features() const { return units_ + (bias_ ? 1 : 0); }
  std::int64_t samples() const { return samples_; }
  // Lower triangle of X^T X [features x features] (upper part unspecified), after Flush.
  const MatrixXd& xtx_lower() const { return xtx_; }
  // X^T Y [features x classes], after Flush.
  const MatrixXd& xty() const { return xty_; }

 private:
  int units_;
  int classes_;
  bool bias_;
  MatrixXd xtx_;
  MatrixXd xty_;
  int block() const;
  // Writes x (and the bias 1) into the pending block's next column.
  void StageSample(const float* x);

  XtxPrecision precision_;
  MatrixXd pending_;          // kDouble: [features x block]
  MatrixXf pending_f_;        // kMixed: [ld x block], rows [features, ld) zero
  MatrixXd pending_targets_;  // [classes x block], allocated by the first AddTarget
  int pending_count_ = 0;
  std::int64_t samples_ = 0;
};

// The trained readout.
class RidgeReadout {
 public:
  // @pre w_out is [(units + bias) x classes].
  RidgeReadout(int units, bool bias, MatrixXd w_out);
  // A readout of the extended state [x(t); u(t)] (the common ESN readout that also sees the
  // input, e.g. Lukosevicius 2012, "A practical guide to applying echo state networks",
  // Sec. 3.1): w_out rows [x (units); u (inputs); bias], trained on samples gathered in that
  // order (bias appended by the accumulator). Applied to state columns, whose u rows start at
  // Np + 8 (reservoir.h). @pre w_out is [(units + inputs + bias) x classes].
  RidgeReadout(int units, int inputs, bool bias, MatrixXd w_out);

  int units() const { return units_; }
  int inputs() const { return inputs_; }
  bool bias() const { return bias_; }
  int classes() const { return static_cast<int>(w_out_.cols()); }
  // W_out [(N + bias) x classes], double, as solved.
  const MatrixXd& w_out() const { return w_out_; }

  // Eq. 5 for n state columns laid out as Reservoir state columns (x in rows [0, N), the
  // constant 1 in row Np = N rounded up to 8), leading dimension ldz: labels[j] = argmax,
  // ties to the lowest class. `scores` is a workspace of padded_classes() x n floats.
  void Predict(const float* z, int ldz, int n, float* scores, int* labels) const;
  // The outputs W_out^T x alone (vector targets): scores [padded_classes() x n], the same
  // bits as Predict's scores.
  void Outputs(const float* z, int ldz, int n, float* scores) const;
  // The first `rows` rows of Outputs alone: scores [rows x n], the same bits as those rows
  // of Outputs's. @pre rows % 8 == 0, 8 <= rows <= padded_classes().
  void LeadingOutputs(const float* z, int ldz, int n, int rows, float* scores) const;
  int padded_classes() const { return static_cast<int>(packed_.rows()); }

 private:
  int units_;
  int inputs_ = 0;
  bool bias_;
  MatrixXd w_out_;
  // [padded_classes x (Np + 1)] float W_out^T; column Np holds the bias weights; with
  // inputs, [padded_classes x (Np + 8 + inputs)], the u weights from column Np + 8.
  MatrixXf packed_;
};

// Solves Eq. 4 with LLT (LDLT if LLT fails) in double. @throws InputError if lambda < 0 or
// no sample was added.
RidgeReadout SolveRidge(RidgeAccumulator& accumulator, double lambda);
// The same for an accumulator of extended states [x (units); u] (its units() = units + D).
RidgeReadout SolveRidgeExtended(RidgeAccumulator& accumulator, int units, double lambda);

// Convenience for tests and small problems: the same solution from an explicit X
// [samples x N] and labels (via the accumulator).
RidgeReadout FitRidge(ConstRef<MatrixXf> x, const std::vector<int>& labels, int classes, bool bias,
                      double lambda, XtxPrecision precision = XtxPrecision::kDouble);
// The same for vector targets y [samples x outputs].
RidgeReadout FitRidgeVector(ConstRef<MatrixXf> x, ConstRef<MatrixXf> y, bool bias, double lambda,
                            XtxPrecision precision = XtxPrecision::kDouble);

}  // namespace nicobench::esn
