#include "core/esn/fixed_order_product.h"

#include <gtest/gtest.h>

#include <cstring>

#include "core/common/eigen_types.h"
#include "core/common/random.h"

namespace nicobench::esn {
namespace {

MatrixXf RandomMatrix(int rows, int cols, std::uint64_t stream) {
  Rng rng(5, stream);
  MatrixXf m(rows, cols);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.Uniform(-1, 1));
  return m;
}

TEST(FixedOrderProductTest, MatchesDoubleProduct) {
  for (int m : {8, 24, 40, 64, 136}) {
    for (int k : {1, 7, 100}) {
      for (int n : {1, 3, 4, 9}) {
        const MatrixXf a = RandomMatrix(m, k, 1), b = RandomMatrix(k, n, 2);
        MatrixXf c(m, n);
        FixedOrderProduct(a.data(), m, b.data(), k, c.data(), m, m, k, n);
        const MatrixXd ref = a.cast<double>() * b.cast<double>();
        EXPECT_LT((c.cast<double>() - ref).cwiseAbs().maxCoeff(), 1e-5 * k)
            << m << " " << k << " " << n;
      }
    }
  }
}

// The property the ESN relies on: a column's bits do not depend on its batch.
TEST(FixedOrderProductTest, ColumnBitsDoNotDependOnBatchSize) {
  const int m = 312, k = 331;
  const MatrixXf a = RandomMatrix(m, k, 3), b = RandomMatrix(k, 37, 4);
  MatrixXf all(m, 37);
  FixedOrderProduct(a.data(), m, b.data(), k, all.data(), m, m, k, 37);
  for (int j = 0; j < 37; ++j) {
    VectorXf one(m);
    FixedOrderProduct(a.data(), m, b.col(j).data(), k, one.data(), m, m, k, 1);
    EXPECT_EQ(0, std::memcmp(one.data(), all.col(j).data(), m * sizeof(float))) << "column " << j;
  }
}

TEST(FixedOrderProductTest, HonoursLeadingDimensions) {
  const MatrixXf a = RandomMatrix(20, 9, 5), b = RandomMatrix(15, 6, 6);
  MatrixXf c = MatrixXf::Constant(24, 6, 7.0f);
  // A's first 16 rows (lda 20), B's first 9 rows (ldb 15), C's first 16 rows (ldc 24).
  FixedOrderProduct(a.data(), 20, b.data(), 15, c.data(), 24, 16, 9, 6);
  const MatrixXd ref = a.topRows(16).cast<double>() * b.topRows(9).cast<double>();
  EXPECT_LT((c.topRows(16).cast<double>() - ref).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_TRUE((c.bottomRows(8).array() == 7.0f).all());
}

// Skipping zeros changes no bit: the CSR product equals the dense fixed-order product.
TEST(FixedOrderProductTest, CsrProductEqualsDenseBitForBit) {
  const int m = 104, k = 131;
  MatrixXf a = RandomMatrix(m, k, 7);
  Rng rng(9, 0);
  for (int i = 0; i < a.size(); ++i) {
    if (rng.Uniform() < 0.85) a.data()[i] = 0.0f;
  }
  a.row(5).setZero();  // an empty row
  const CsrMatrix csr = ToCsr(a.data(), m, m, k);
  for (int n : {1, 7, 8, 30, 64, 70}) {
    const MatrixXf b = RandomMatrix(k, n, 8);
    MatrixXf dense(m, n), sparse(m, n);
    std::vector<float> work(CsrProductWorkspace(csr, n));
    FixedOrderProduct(a.data(), m, b.data(), k, dense.data(), m, m, k, n);
    CsrProduct(csr, b.data(), k, sparse.data(), m, n, work.data());
    EXPECT_EQ(0, std::memcmp(dense.data(), sparse.data(), dense.size() * sizeof(float))) << n;
  }
}

}  // namespace
}  // namespace nicobench::esn
