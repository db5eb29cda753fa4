// A float matrix product whose every output element is summed in one fixed order.
//
// C(i, j) = fma(A(i, k-1), B(k-1, j), ... fma(A(i, 1), B(1, j), A(i, 0) * B(0, j)))
// for every i and j, whatever the number of columns n and whichever micro-kernel
// computes the element. A column of C therefore has the same bits whether it is computed
// alone (one reservoir stepped online) or inside a batch of trials advanced in lockstep.
// Eigen's GEMM does not promise that (its k-blocking and its GEMV path depend on the
// sizes), which is why the reservoir and the readout use this kernel.
//
// Speed: register-blocked micro-kernels (AVX2/FMA 24 x 4, AVX-512 48 x 8, and narrower
// ones for the edges); without AVX2/FMA a scalar std::fma loop gives the same bits, only
// slower. FixedOrderProduct, CsrProduct and AddGramLower run the AVX-512 copy of their
// kernels on a v4 CPU (simd_kernels.h), with the same bits.
#pragma once

#include <vector>

namespace nicobench::esn {

// C[m x n] = A[m x k] * B[k x n], all column-major with leading dimensions lda, ldb, ldc.
// C is overwritten. @pre m % 8 == 0, k >= 1, n >= 0, lda >= m, ldb >= k, ldc >= m,
// C does not overlap A or B.
void FixedOrderProduct(const float* a, int lda, const float* b, int ldb, float* c, int ldc, int m,
                       int k, int n);

// A in compressed sparse rows, for products that skip A's zeros. Skipping a zero term
// does not change any bit: every chain starts at +0, the sum never becomes -0 (round to
// nearest gives -0 only for -0 + -0), and fma(0, b, s) == s for finite b and s != -0.
// So CsrProduct equals FixedOrderProduct bit for bit on finite inputs.
//
// The nonzeros are grouped by blocks of `block_cols` columns (block-major, then row, then
// column): the product runs block by block, so the rows of B one block reads stay in the
// L1 cache instead of every row of A fetching its ~k/10 rows of B from L2. Each element
// continues its chain from block to block, in ascending column order: the blocking changes
// no bit.
struct CsrMatrix {
  int rows = 0;
  int cols = 0;
  int block_cols = 0;          // columns per block (>= cols: one block, plain CSR)
  std::vector<int> row_start;  // [blocks() * rows + 1]: block b, row i is
                               // [row_start[b * rows + i], row_start[b * rows + i + 1])
  std::vector<int> col;        // [nnz], ascending within a block's row
  std::vector<float> value;    // [nnz]
  int nonzeros() const { return static_cast<int>(value.size()); }
  int blocks() const { return cols <= block_cols ? 1 : (cols + block_cols - 1) / block_cols; }
};

// Columns per block of ToCsr: 128 rows of a 64-wide float panel are 32 KiB, which stays
// in the 48 KiB L1 data cache of a Zen 4/5 core (32 KiB on most Intel cores: still a
// quarter of the L2 traffic of the unblocked product).
inline constexpr int kCsrBlockCols = 128;

// The nonzeros of A [m x k] (column-major, lda), in blocks of block_cols columns
// (0: one block). @pre block_cols >= 0.
CsrMatrix ToCsr(const float* a, int lda, int m, int k, int block_cols = kCsrBlockCols);

// Bytes of workspace CsrProduct needs for n columns, in floats.
int CsrProductWorkspace(const CsrMatrix& a, int n);

// C[m x n] = A * B for B [k x n] (column-major, ldb), C column-major (ldc), overwritten.
// Vectorised across the columns of B (B is transposed into `workspace`, which must hold
// CsrProductWorkspace(a, n) floats). @pre a.cols == k.
void CsrProduct(const CsrMatrix& a, const float* b, int ldb, float* c, int ldc, int n,
                float* workspace);

// c += A A^T on the lower triangle, for A [n x k] float (column-major, lda) and c [n x n]
// double (column-major, ldc). Each element of A A^T is first summed in float, as one FMA
// chain over p = 0..k-1 in order (the FixedOrderProduct rule), then added to c in double;
// so the result does not depend on the ISA, the tiling or the thread count. Some elements
// above the diagonal (inside diagonal tiles) are also updated; treat the upper triangle as
// unspecified. @pre lda >= n, ldc >= n.
void AddGramLower(const float* a, int lda, int n, int k, double* c, int ldc);

}  // namespace nicobench::esn
