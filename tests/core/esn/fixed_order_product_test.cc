#include "core/esn/fixed_order_product.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/isa.h"
#include "core/common/random.h"
#include "core/esn/simd_kernels.h"

namespace nicobench::esn {
namespace {

MatrixXf RandomMatrix(int rows, int cols, std::uint64_t stream) {
  Rng rng(5, stream);
  MatrixXf m(rows, cols);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.Uniform(-1, 1));
  return m;
}

TEST(FixedOrderProductTest, MatchesDoubleProduct) {
  for (int m : {8, 16, 24, 40, 64, 136}) {
    for (int k : {1, 5, 7, 100}) {
      for (int n : {1, 3, 4, 7, 9, 17}) {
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

// Skipping zeros changes no bit: the CSR product equals the dense fixed-order product,
// whatever the column blocking (one block, blocks that split the columns unevenly, blocks
// of one column) and the leading dimensions.
TEST(FixedOrderProductTest, CsrProductEqualsDenseBitForBit) {
  const int m = 104, k = 131;
  MatrixXf a = RandomMatrix(m, k, 7);
  Rng rng(9, 0);
  for (int i = 0; i < a.size(); ++i) {
    if (rng.Uniform() < 0.85) a.data()[i] = 0.0f;
  }
  a.row(5).setZero();  // an empty row
  a.col(3).setZero();  // an empty column
  for (int block_cols : {0, 1, 16, 40, 128, 131, 500}) {
    const CsrMatrix csr = ToCsr(a.data(), m, m, k, block_cols);
    EXPECT_EQ(csr.row_start.size(), static_cast<std::size_t>(csr.blocks() * m + 1));
    EXPECT_EQ(csr.nonzeros(), (a.array() != 0.0f).count());
    for (int n : {1, 7, 8, 30, 64, 70, 130}) {
      const MatrixXf b = RandomMatrix(k + 5, n, 8);                       // ldb k + 5
      MatrixXf dense(m, n), sparse = MatrixXf::Constant(m + 3, n, 7.0f);  // ldc m + 3
      std::vector<float> work(CsrProductWorkspace(csr, n));
      FixedOrderProduct(a.data(), m, b.data(), k + 5, dense.data(), m, m, k, n);
      CsrProduct(csr, b.data(), k + 5, sparse.data(), m + 3, n, work.data());
      for (int j = 0; j < n; ++j) {
        ASSERT_EQ(0, std::memcmp(dense.col(j).data(), sparse.col(j).data(), m * sizeof(float)))
            << block_cols << " " << n << " " << j;
      }
      EXPECT_TRUE((sparse.bottomRows(3).array() == 7.0f).all()) << block_cols << " " << n;
    }
  }
}

// Lower triangle of c (n x n, ldc) as a dense matrix, the upper part zeroed.
MatrixXd Lower(const MatrixXd& c, int n) {
  return MatrixXd(c.topLeftCorner(n, n).triangularView<Eigen::Lower>());
}

// A A^T accumulated into double: within the float summation bound of each element,
// k * 2^-24 * sum_p |a_ip a_jp|, of the double product, added to what c held.
TEST(AddGramLowerTest, AddsAAtWithinTheFloatSummationBound) {
  for (int m : {8, 16, 24, 48, 72, 136}) {
    for (int k : {0, 1, 5, 256}) {
      for (int n : {m - 7, m}) {
        const MatrixXf a = RandomMatrix(m, k, 10);  // n rows used, lda m
        const MatrixXd start = RandomMatrix(n + 3, n, 11).cast<double>();
        MatrixXd c = start;
        AddGramLower(a.data(), m, n, k, c.data(), n + 3);
        const MatrixXd ad = a.topRows(n).cast<double>();
        const MatrixXd want = start.topRows(n) + ad * ad.transpose();
        const MatrixXd bound = k * std::ldexp(1.0, -24) * ad.cwiseAbs() * ad.cwiseAbs().transpose();
        const MatrixXd err = (Lower(c, n) - Lower(want, n)).cwiseAbs();
        EXPECT_TRUE((err.array() <= Lower(bound, n).array() + 1e-12).all()) << m << " " << k << " " << n;
        // The rows below n (ldc padding) are not touched.
        EXPECT_EQ(c.bottomRows(3), start.bottomRows(3)) << m << " " << k << " " << n;
      }
    }
  }
}

// Each element is the fixed-order float sum: the same bits as FixedOrderProduct(A, A^T).
TEST(AddGramLowerTest, EqualsTheFixedOrderProductBitForBit) {
  const int m = 112, k = 77;
  const MatrixXf a = RandomMatrix(m, k, 12);
  const MatrixXf at = a.transpose();
  MatrixXf product(m, m);
  FixedOrderProduct(a.data(), m, at.data(), k, product.data(), m, m, k, m);
  MatrixXd c = MatrixXd::Zero(m, m);
  AddGramLower(a.data(), m, m, k, c.data(), m);
  for (int j = 0; j < m; ++j) {
    for (int i = j; i < m; ++i) {
      ASSERT_EQ(c(i, j), static_cast<double>(product(i, j))) << i << " " << j;
    }
  }
}

#if defined(NICOBENCH_HAVE_V4_KERNELS)
// The v3 and v4 copies of the dispatched kernels give identical bits.
TEST(SimdKernelsTest, V3AndV4GiveIdenticalBits) {
  if (!CpuHasV4()) GTEST_SKIP() << "this CPU has no AVX-512";
  const int lda = 1008, k = 200, n = 1001;
  const MatrixXf a = RandomMatrix(lda, k, 13);
  MatrixXd c3 = MatrixXd::Zero(n, n), c4 = MatrixXd::Zero(n, n);
  std::vector<float> work(std::max(v3::GramWorkspace(n, k), v4::GramWorkspace(n, k)));
  v3::AddGramLower(a.data(), lda, n, k, c3.data(), n, work.data());
  v4::AddGramLower(a.data(), lda, n, k, c4.data(), n, work.data());
  for (int j = 0; j < n; ++j) {  // the lower triangle (the upper one is unspecified)
    ASSERT_EQ(0, std::memcmp(&c3(j, j), &c4(j, j), (n - j) * sizeof(double))) << j;
  }

  // The dense kernel on the shapes of the prediction blocks, a readout step and a single
  // streaming column.
  for (const auto& [m, k, nc] :
       {std::tuple{1032, 256, 141}, {112, 1040, 64}, {1000, 1040, 1}, {40, 9, 13}}) {
    const MatrixXf a = RandomMatrix(m, k, 17), b = RandomMatrix(k, nc, 18);
    MatrixXf d3(m, nc), d4(m, nc);
    v3::DenseProduct(a.data(), m, b.data(), k, d3.data(), m, m, k, nc);
    v4::DenseProduct(a.data(), m, b.data(), k, d4.data(), m, m, k, nc);
    EXPECT_EQ(0, std::memcmp(d3.data(), d4.data(), d3.size() * sizeof(float))) << m << " " << nc;
  }

  MatrixXf w = RandomMatrix(96, 131, 14);
  Rng rng(15, 0);
  for (int i = 0; i < w.size(); ++i) {
    if (rng.Uniform() < 0.9) w.data()[i] = 0.0f;
  }
  const CsrMatrix csr = ToCsr(w.data(), 96, 96, 131, /*block_cols=*/40);
  ASSERT_EQ(csr.blocks(), 4);
  for (int width = 8; width <= 64; width += 8) {
    const MatrixXf bt = RandomMatrix(width, 131, 16);  // row-major [131 x width]
    MatrixXf out3(width, 96), out4(width, 96);
    v3::CsrPanel(96, csr.blocks(), csr.row_start.data(), csr.col.data(), csr.value.data(),
                 bt.data(), width, out3.data());
    v4::CsrPanel(96, csr.blocks(), csr.row_start.data(), csr.col.data(), csr.value.data(),
                 bt.data(), width, out4.data());
    EXPECT_EQ(0, std::memcmp(out3.data(), out4.data(), out3.size() * sizeof(float))) << width;
  }
}
#endif

}  // namespace
}  // namespace nicobench::esn
