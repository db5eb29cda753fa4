#include "core/windowing/standardizer.h"

#include <cmath>

#include "core/common/check.h"

namespace nicobench::windowing {

Standardizer::Standardizer(VectorXd mean, VectorXd stddev)
    : mean_(std::move(mean)), stddev_(std::move(stddev)) {
  NB_THROW_UNLESS(mean_.size() == stddev_.size(),
                  "standardizer: expected as many means as stds, got " << mean_.size() << " and "
                                                                       << stddev_.size());
  for (Eigen::Index i = 0; i < stddev_.size(); ++i) {
    NB_THROW_UNLESS(std::isfinite(mean_(i)),
                    "standardizer: mean of feature " << i << ": expected finite, got " << mean_(i));
    NB_THROW_UNLESS(
        std::isfinite(stddev_(i)) && stddev_(i) > 0.0,
        "standardizer: std of feature " << i << ": expected finite and > 0, got " << stddev_(i));
  }
  mean_f_ = mean_.cast<float>();
  inv_stddev_f_ = stddev_.cwiseInverse().cast<float>();
}

Standardizer Standardizer::Fit(ConstRef<MatrixXf> samples, std::span<const std::string> names) {
  const Eigen::Index d = samples.rows(), n = samples.cols();
  NB_THROW_UNLESS(names.empty() || static_cast<Eigen::Index>(names.size()) == d,
                  "standardizer: names: expected 0 or " << d << ", got " << names.size());
  NB_THROW_UNLESS(n > 0, "standardizer: training samples: expected at least 1, got 0");
  const auto name = [&](Eigen::Index i) {
    return names.empty() ? std::string() : " (" + names[i] + ")";
  };
  VectorXd mean(d), stddev(d);
  for (Eigen::Index i = 0; i < d; ++i) {
    // Two passes in double per feature: exact enough for any window count.
    const auto row = samples.row(i).cast<double>();
    NB_THROW_UNLESS(row.allFinite(),
                    "standardizer: feature " << i << name(i) << ": expected finite values");
    mean(i) = row.mean();
    stddev(i) = std::sqrt((row.array() - mean(i)).square().sum() / static_cast<double>(n));
    NB_THROW_UNLESS(stddev(i) > 0.0, "standardizer: feature "
                                         << i << name(i) << ": expected a varying feature, got "
                                         << "zero variance over " << n << " training samples");
  }
  return Standardizer(std::move(mean), std::move(stddev));
}

MatrixXf Standardizer::Transform(ConstRef<MatrixXf> x) const {
  MatrixXf out = x;
  TransformInPlace(out);
  return out;
}

void Standardizer::TransformInPlace(Eigen::Ref<MatrixXf> x) const {
  NB_THROW_UNLESS(x.rows() == size(),
                  "standardizer: input: expected " << size() << " features, got " << x.rows());
  x.array().colwise() -= mean_f_.array();
  x.array().colwise() *= inv_stddev_f_.array();
}

MatrixXf Standardizer::TransformRows(ConstRef<MatrixXf> frames, std::span<const int> rows,
                                     const Parallelism& parallelism) const {
  MatrixXf out(size(), frames.cols());
  TransformRowsInto(frames, rows, out, parallelism);
  return out;
}

void Standardizer::TransformRowsInto(ConstRef<MatrixXf> frames, std::span<const int> rows,
                                     Eigen::Ref<MatrixXf> out,
                                     const Parallelism& parallelism) const {
  NB_THROW_UNLESS(static_cast<Eigen::Index>(rows.size()) == size(),
                  "standardizer: rows: expected " << size() << ", got " << rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    NB_THROW_UNLESS(
        rows[i] >= 0 && rows[i] < frames.rows(),
        "standardizer: row " << i << ": expected [0, " << frames.rows() << "), got " << rows[i]);
  }
  NB_THROW_UNLESS(out.rows() == size() && out.cols() == frames.cols(),
                  "standardizer: output: expected " << size() << " x " << frames.cols() << ", got "
                                                    << out.rows() << " x " << out.cols());
  const Eigen::Index d = size(), n = frames.cols();
  const float* mean = mean_f_.data();
  const float* inv_std = inv_stddev_f_.data();
  const int* row_index = rows.data();
#pragma omp parallel for num_threads(parallelism.num_threads()) schedule(static)
  for (Eigen::Index f = 0; f < n; ++f) {
    const float* column = frames.data() + f * frames.outerStride();
    float* target = out.data() + f * out.outerStride();
    for (Eigen::Index i = 0; i < d; ++i) {
      target[i] = (column[row_index[i]] - mean[i]) * inv_std[i];
    }
  }
}

}  // namespace nicobench::windowing
