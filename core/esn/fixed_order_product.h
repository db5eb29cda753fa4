// A float matrix product whose every output element is summed in one fixed order.
//
// C(i, j) = fma(A(i, k-1), B(k-1, j), ... fma(A(i, 1), B(1, j), A(i, 0) * B(0, j)))
// for every i and j, whatever the number of columns n and whichever micro-kernel
// computes the element. A column of C therefore has the same bits whether it is computed
// alone (one reservoir stepped online) or inside a batch of trials advanced in lockstep.
// Eigen's GEMM does not promise that (its k-blocking and its GEMV path depend on the
// sizes), which is why the reservoir and the readout use this kernel.
//
// Speed: register-blocked AVX2/FMA micro-kernels (24 x 4, 8 x 4, 64 x 1, 8 x 1); without
// AVX2/FMA a scalar std::fma loop gives the same bits, only slower.
#pragma once

namespace nicobench::esn {

// C[m x n] = A[m x k] * B[k x n], all column-major with leading dimensions lda, ldb, ldc.
// C is overwritten. @pre m % 8 == 0, k >= 1, n >= 0, lda >= m, ldb >= k, ldc >= m,
// C does not overlap A or B.
void FixedOrderProduct(const float* a, int lda, const float* b, int ldb, float* c, int ldc, int m,
                       int k, int n);

}  // namespace nicobench::esn
