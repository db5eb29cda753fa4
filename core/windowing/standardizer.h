// Z-score normalisation with training-set statistics (paper Sec. 2.3 and 4.2): fit once
// on the training windows of one feature set (arm or hand, separately), then apply the
// same mean and standard deviation to windows, raw frames or SOM/ESN inputs.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/common/sequence_share.h"

namespace nicobench::windowing {

class Standardizer {
 public:
  // From stored statistics (for example read back from a results file).
  // @throws InputError when the sizes differ, or a std is not finite and > 0.
  Standardizer(VectorXd mean, VectorXd stddev);

  // Mean and population standard deviation (divide by n) of every row of `samples`
  // ([features x samples], accumulated in double), so the fitted samples transform to
  // mean 0 and population variance 1 exactly (up to rounding).
  // @param names  optional feature names used in error messages (empty or one per row).
  // @throws InputError when there are no samples, a value is not finite, or a feature has
  //         zero variance (no epsilon is added: a constant SOM input is a selection bug
  //         that must surface; the message names the feature).
  static Standardizer Fit(ConstRef<MatrixXf> samples, std::span<const std::string> names = {});
  // The same over a sequence of samples held in parts (`samples` is this holder's part of
  // `share`): the sums run in sample order through the parts, so every holder gets the
  // statistics one process fits on the whole sequence, bit for bit.
  static Standardizer Fit(ConstRef<MatrixXf> samples, std::span<const std::string> names,
                          const SequenceShare& share);

  Eigen::Index size() const { return mean_.size(); }
  const VectorXd& mean() const { return mean_; }
  const VectorXd& stddev() const { return stddev_; }

  // (x - mean) / std, row by row. @throws InputError when x.rows() != size().
  MatrixXf Transform(ConstRef<MatrixXf> x) const;
  void TransformInPlace(Eigen::Ref<MatrixXf> x) const;

  // Gathers the rows `rows` of raw frames ([variables x frames]) and standardises them in
  // one pass: the result is [rows.size() x frames.cols()]; rows[i] is standardised with
  // feature i's statistics. Frames are split over `parallelism`'s threads.
  // @throws InputError when rows.size() != size() or a row is out of range.
  MatrixXf TransformRows(ConstRef<MatrixXf> frames, std::span<const int> rows,
                         const Parallelism& parallelism = Parallelism::Serial()) const;
  // The same into a preallocated [size() x frames.cols()] output (no allocation, for
  // stages that z-score batch after batch).
  // @throws InputError as TransformRows, or when `out` has the wrong shape.
  void TransformRowsInto(ConstRef<MatrixXf> frames, std::span<const int> rows,
                         Eigen::Ref<MatrixXf> out,
                         const Parallelism& parallelism = Parallelism::Serial()) const;

 private:
  VectorXd mean_;
  VectorXd stddev_;
  // Cached float versions for the hot transform.
  VectorXf mean_f_;
  VectorXf inv_stddev_f_;
};

}  // namespace nicobench::windowing
