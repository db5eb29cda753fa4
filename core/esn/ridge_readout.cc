#include "core/esn/ridge_readout.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "core/common/check.h"
#include "core/esn/fixed_order_product.h"

namespace nicobench::esn {

namespace {

// Rows of the float block: features rounded up to 8 (aligned sample columns).
int BlockRows(int features) { return (features + 7) / 8 * 8; }

}  // namespace

RidgeAccumulator::RidgeAccumulator(int units, int classes, bool bias, int block,
                                   XtxPrecision precision)
    : units_(units), classes_(classes), bias_(bias), precision_(precision) {
  NB_DEMAND(units >= 1 && classes >= 1 && block >= 1);
  xtx_ = MatrixXd::Zero(features(), features());
  xty_ = MatrixXd::Zero(features(), classes);
  if (precision_ == XtxPrecision::kDouble) {
    pending_.resize(features(), block);
  } else {
    pending_f_ = MatrixXf::Zero(BlockRows(features()), block);
  }
}

void RidgeAccumulator::Add(const float* x, int label) {
  NB_DEMAND(label >= 0 && label < classes_);
  // X^T Y with one-hot Y: the sample adds to its class column only (in double both ways).
  double* y = xty_.col(label).data();
  if (precision_ == XtxPrecision::kDouble) {
    double* col = pending_.col(pending_count_).data();
    for (int i = 0; i < units_; ++i) col[i] = x[i];
    if (bias_) col[units_] = 1.0;
    for (int i = 0; i < features(); ++i) y[i] += col[i];
  } else {
    float* col = pending_f_.col(pending_count_).data();
    std::copy_n(x, units_, col);
    if (bias_) col[units_] = 1.0f;
    for (int i = 0; i < features(); ++i) y[i] += static_cast<double>(col[i]);
  }
  ++samples_;
  const Eigen::Index block =
      precision_ == XtxPrecision::kDouble ? pending_.cols() : pending_f_.cols();
  if (++pending_count_ == block) Flush();
}

void RidgeAccumulator::Flush() {
  if (pending_count_ == 0) return;
  if (precision_ == XtxPrecision::kDouble) {
    xtx_.selfadjointView<Eigen::Lower>().rankUpdate(pending_.leftCols(pending_count_));
  } else {
    const int f = features();
    AddGramLower(pending_f_.data(), static_cast<int>(pending_f_.rows()), f, pending_count_,
                 xtx_.data(), f);
  }
  pending_count_ = 0;
}

void RidgeAccumulator::Merge(RidgeAccumulator& other) {
  NB_DEMAND(other.units_ == units_ && other.classes_ == classes_ && other.bias_ == bias_ &&
            other.precision_ == precision_);
  Flush();
  other.Flush();
  xtx_.triangularView<Eigen::Lower>() += other.xtx_;
  xty_ += other.xty_;
  samples_ += other.samples_;
}

RidgeReadout::RidgeReadout(int units, bool bias, MatrixXd w_out)
    : units_(units), bias_(bias), w_out_(std::move(w_out)) {
  NB_THROW_UNLESS(w_out_.rows() == units + (bias ? 1 : 0) && w_out_.cols() >= 1,
                  "readout: W_out: expected " << units + (bias ? 1 : 0) << " x classes, got "
                                              << w_out_.rows() << " x " << w_out_.cols());
  const int padded_units = (units + 7) / 8 * 8;
  const int padded_classes = (classes() + 7) / 8 * 8;
  packed_ = MatrixXf::Zero(padded_classes, padded_units + 1);
  packed_.topLeftCorner(classes(), units) = w_out_.topRows(units).transpose().cast<float>();
  if (bias_)
    packed_.col(padded_units).head(classes()) = w_out_.row(units).transpose().cast<float>();
}

void RidgeReadout::Predict(const float* z, int ldz, int n, float* scores, int* labels) const {
  const int m = padded_classes();
  FixedOrderProduct(packed_.data(), m, z, ldz, scores, m, m, static_cast<int>(packed_.cols()), n);
  for (int j = 0; j < n; ++j) {
    const float* s = scores + static_cast<long>(j) * m;
    int best = 0;
    for (int c = 1; c < classes(); ++c) {
      if (s[c] > s[best]) best = c;
    }
    labels[j] = best;
  }
}

RidgeReadout SolveRidge(RidgeAccumulator& acc, double lambda) {
  NB_THROW_UNLESS(lambda >= 0.0, "readout.lambda: expected >= 0, got " << lambda);
  acc.Flush();
  NB_THROW_UNLESS(acc.samples() > 0, "readout: no training samples were collected");
  MatrixXd a = acc.xtx_lower().selfadjointView<Eigen::Lower>();
  a.diagonal().array() += lambda;
  Eigen::LLT<MatrixXd> llt(a);
  MatrixXd w_out;
  if (llt.info() == Eigen::Success) {
    w_out = llt.solve(acc.xty());
  } else {
    Eigen::LDLT<MatrixXd> ldlt(a);
    NB_DEMAND(ldlt.info() == Eigen::Success);
    w_out = ldlt.solve(acc.xty());
  }
  return RidgeReadout(acc.units(), acc.bias(), std::move(w_out));
}

RidgeReadout FitRidge(ConstRef<MatrixXf> x, const std::vector<int>& labels, int classes, bool bias,
                      double lambda, XtxPrecision precision) {
  NB_DEMAND(static_cast<Eigen::Index>(labels.size()) == x.rows());
  RidgeAccumulator acc(static_cast<int>(x.cols()), classes, bias, 7, precision);
  const MatrixXf xt = x.transpose();  // one sample per column
  for (Eigen::Index i = 0; i < x.rows(); ++i) acc.Add(xt.col(i).data(), labels[i]);
  return SolveRidge(acc, lambda);
}

}  // namespace nicobench::esn
