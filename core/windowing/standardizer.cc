#include "core/windowing/standardizer.h"

#include <cmath>
#include <cstdint>
#include <vector>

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
  return Fit(samples, names, WholeSequence(samples.cols()));
}

Standardizer Standardizer::Fit(ConstRef<MatrixXf> samples, std::span<const std::string> names,
                               const SequenceShare& share) {
  const Eigen::Index d = samples.rows();
  const std::int64_t n = share.total();
  NB_THROW_UNLESS(names.empty() || static_cast<Eigen::Index>(names.size()) == d,
                  "standardizer: names: expected 0 or " << d << ", got " << names.size());
  NB_THROW_UNLESS(n > 0, "standardizer: training samples: expected at least 1, got 0");
  const auto name = [&](Eigen::Index i) {
    return names.empty() ? std::string() : " (" + names[i] + ")";
  };
  // Counted over all parts first, so that every holder throws, not one alone.
  std::vector<std::int64_t> non_finite(static_cast<std::size_t>(d), 0);
  for (Eigen::Index i = 0; i < d; ++i) non_finite[i] = samples.row(i).allFinite() ? 0 : 1;
  share.SumCounts(non_finite);
  for (Eigen::Index i = 0; i < d; ++i) {
    NB_THROW_UNLESS(non_finite[i] == 0,
                    "standardizer: feature " << i << name(i) << ": expected finite values");
  }
  // Two passes in double per feature, each a sequential sum in sample order: exact enough
  // for any window count, and the same bits for any split of the samples.
  VectorXd mean = VectorXd::Zero(d), stddev = VectorXd::Zero(d);
  share.InOrder({mean.data(), static_cast<std::size_t>(d)}, [&](std::span<double> sum) {
    for (Eigen::Index i = 0; i < d; ++i) {
      double s = sum[i];
      for (Eigen::Index c = 0; c < samples.cols(); ++c) s += static_cast<double>(samples(i, c));
      sum[i] = s;
    }
  });
  mean /= static_cast<double>(n);
  share.InOrder({stddev.data(), static_cast<std::size_t>(d)}, [&](std::span<double> sum) {
    for (Eigen::Index i = 0; i < d; ++i) {
      double s = sum[i];
      for (Eigen::Index c = 0; c < samples.cols(); ++c) {
        const double centred = static_cast<double>(samples(i, c)) - mean(i);
        s += centred * centred;
      }
      sum[i] = s;
    }
  });
  for (Eigen::Index i = 0; i < d; ++i) {
    stddev(i) = std::sqrt(stddev(i) / static_cast<double>(n));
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
