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

int RidgeAccumulator::block() const {
  return static_cast<int>(precision_ == XtxPrecision::kDouble ? pending_.cols()
                                                                : pending_f_.cols());
}

void RidgeAccumulator::StageSample(const float* x) {
  if (precision_ == XtxPrecision::kDouble) {
    double* col = pending_.col(pending_count_).data();
    for (int i = 0; i < units_; ++i) col[i] = x[i];
    if (bias_) col[units_] = 1.0;
  } else {
    float* col = pending_f_.col(pending_count_).data();
    std::copy_n(x, units_, col);
    if (bias_) col[units_] = 1.0f;
  }
}

void RidgeAccumulator::Add(const float* x, int label) {
  NB_DEMAND(label >= 0 && label < classes_);
  StageSample(x);
  if (pending_targets_.size() > 0) pending_targets_.col(pending_count_).setZero();
  // X^T Y with one-hot Y: the sample adds to its class column only (in double).
  double* y = xty_.col(label).data();
  for (int i = 0; i < units_; ++i) y[i] += static_cast<double>(x[i]);
  if (bias_) y[units_] += 1.0;
  ++samples_;
  if (++pending_count_ == block()) Flush();
}

void RidgeAccumulator::AddTarget(const float* x, const float* y) {
  // Targets are buffered beside the samples and added with one GEMM per block.
  if (pending_targets_.size() == 0) pending_targets_ = MatrixXd::Zero(classes_, block());
  StageSample(x);
  double* target = pending_targets_.col(pending_count_).data();
  for (int c = 0; c < classes_; ++c) target[c] = y[c];
  ++samples_;
  if (++pending_count_ == block()) Flush();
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
  if (pending_targets_.size() > 0) {
    const auto targets = pending_targets_.leftCols(pending_count_).transpose();
    if (precision_ == XtxPrecision::kDouble) {
      xty_.noalias() += pending_.leftCols(pending_count_) * targets;
    } else {
      const MatrixXd samples = pending_f_.topLeftCorner(features(), pending_count_).cast<double>();
      xty_.noalias() += samples * targets;
    }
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

void RidgeAccumulator::Reset() {
  xtx_.setZero();
  xty_.setZero();
  pending_count_ = 0;
  samples_ = 0;
}

RidgeAccumulator RidgeAccumulator::FromSums(int units, bool bias, MatrixXd xtx_lower,
                                            MatrixXd xty, std::int64_t samples,
                                            XtxPrecision precision) {
  // The shape of a 1-feature accumulator, then the sums: no features^2 zero matrix made.
  RidgeAccumulator acc(1, static_cast<int>(xty.cols()), false, /*block=*/1, precision);
  acc.units_ = units;
  acc.bias_ = bias;
  NB_DEMAND(xtx_lower.rows() == acc.features() && xtx_lower.cols() == acc.features() &&
            xty.rows() == acc.features() && samples >= 0);
  if (precision == XtxPrecision::kDouble) {
    acc.pending_.resize(acc.features(), 1);
  } else {
    acc.pending_f_ = MatrixXf::Zero(BlockRows(acc.features()), 1);
  }
  acc.xtx_ = std::move(xtx_lower);
  acc.xty_ = std::move(xty);
  acc.samples_ = samples;
  return acc;
}

RidgeReadout::RidgeReadout(int units, bool bias, MatrixXd w_out)
    : RidgeReadout(units, 0, bias, std::move(w_out)) {}

RidgeReadout::RidgeReadout(int units, int inputs, bool bias, MatrixXd w_out)
    : units_(units), inputs_(inputs), bias_(bias), w_out_(std::move(w_out)) {
  const int rows = units + inputs + (bias ? 1 : 0);
  NB_THROW_UNLESS(inputs >= 0 && w_out_.rows() == rows && w_out_.cols() >= 1,
                  "readout: W_out: expected " << rows << " x classes, got " << w_out_.rows()
                                              << " x " << w_out_.cols());
  const int padded_units = (units + 7) / 8 * 8;
  const int padded_classes = (classes() + 7) / 8 * 8;
  packed_ = MatrixXf::Zero(padded_classes, inputs > 0 ? padded_units + 8 + inputs : padded_units + 1);
  packed_.topLeftCorner(classes(), units) = w_out_.topRows(units).transpose().cast<float>();
  if (inputs > 0) {
    packed_.block(0, padded_units + 8, classes(), inputs) =
        w_out_.middleRows(units, inputs).transpose().cast<float>();
  }
  if (bias_) {
    packed_.col(padded_units).head(classes()) =
        w_out_.row(units + inputs).transpose().cast<float>();
  }
}

void RidgeReadout::Outputs(const float* z, int ldz, int n, float* scores) const {
  const int m = padded_classes();
  FixedOrderProduct(packed_.data(), m, z, ldz, scores, m, m, static_cast<int>(packed_.cols()), n);
}

void RidgeReadout::LeadingOutputs(const float* z, int ldz, int n, int rows, float* scores) const {
  NB_DEMAND(rows % 8 == 0 && rows >= 8 && rows <= padded_classes());
  // Each element is one FMA chain over the same columns, whichever rows are computed.
  FixedOrderProduct(packed_.data(), padded_classes(), z, ldz, scores, rows, rows,
                    static_cast<int>(packed_.cols()), n);
}

void RidgeReadout::Predict(const float* z, int ldz, int n, float* scores, int* labels) const {
  const int m = padded_classes();
  Outputs(z, ldz, n, scores);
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

RidgeReadout SolveRidgeExtended(RidgeAccumulator& acc, int units, double lambda) {
  NB_DEMAND(units >= 1 && units <= acc.units());
  RidgeReadout plain = SolveRidge(acc, lambda);
  return RidgeReadout(units, acc.units() - units, acc.bias(), plain.w_out());
}

RidgeReadout FitRidge(ConstRef<MatrixXf> x, const std::vector<int>& labels, int classes, bool bias,
                      double lambda, XtxPrecision precision) {
  NB_DEMAND(static_cast<Eigen::Index>(labels.size()) == x.rows());
  RidgeAccumulator acc(static_cast<int>(x.cols()), classes, bias, 7, precision);
  const MatrixXf xt = x.transpose();  // one sample per column
  for (Eigen::Index i = 0; i < x.rows(); ++i) acc.Add(xt.col(i).data(), labels[i]);
  return SolveRidge(acc, lambda);
}

RidgeReadout FitRidgeVector(ConstRef<MatrixXf> x, ConstRef<MatrixXf> y, bool bias, double lambda,
                            XtxPrecision precision) {
  NB_DEMAND(y.rows() == x.rows() && y.cols() >= 1);
  RidgeAccumulator acc(static_cast<int>(x.cols()), static_cast<int>(y.cols()), bias, 7, precision);
  const MatrixXf xt = x.transpose();
  const MatrixXf yt = y.transpose();
  for (Eigen::Index i = 0; i < x.rows(); ++i) acc.AddTarget(xt.col(i).data(), yt.col(i).data());
  return SolveRidge(acc, lambda);
}

}  // namespace nicobench::esn
