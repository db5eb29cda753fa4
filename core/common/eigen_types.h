// Eigen aliases used across the core. Convention: one sample per column, so a frame
// matrix is [variables x frames] and maps directly onto HDF5's row-major [frames, vars].
#pragma once

#include <Eigen/Core>

namespace nicobench {

using MatrixXf = Eigen::MatrixXf;
using MatrixXd = Eigen::MatrixXd;
using VectorXf = Eigen::VectorXf;
using VectorXd = Eigen::VectorXd;
using VectorXi = Eigen::VectorXi;
using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

template <typename M>
using ConstRef = Eigen::Ref<const M>;

}  // namespace nicobench
