// The hot fixed-order kernels, compiled once per instruction set and picked at run time
// (ActiveIsa, core/common/isa.h): simd_kernels_v3.cc with the build's x86-64-v3 flags,
// simd_kernels_v4.cc with -march=x86-64-v4 (AVX-512). Both copies come from one source,
// simd_kernels.inc, and compute every output element as the same chain of float FMAs in
// the same order; only the number of lanes per instruction differs. Lanes are independent
// and FMA is correctly rounded, so v3 and v4 give identical bits (tested).
//
// Internal to core/esn: callers use FixedOrderProduct, CsrProduct and AddGramLower
// (fixed_order_product.h), FindBmuTransposed (esn_inputs.h) and the prediction decoders
// (primitive_prediction.h).
#pragma once

#include <cstdint>

namespace nicobench::esn {

#define NICOBENCH_SIMD_KERNEL_DECLARATIONS                                                       \
  /* ct [rows x width] (row-major) = A (CSR in `blocks` column blocks, CsrMatrix)        */      \
  /* * bt [cols x width] (row-major); width % 8 == 0, 8 <= width <= 64.                    */    \
  void CsrPanel(int rows, int blocks, const int* row_start, const int* col, const float* value,  \
                const float* bt, int width, float* ct);                                          \
  /* FixedOrderProduct's dense kernel (fixed_order_product.h): C = A B, every element     */     \
  /* one FMA chain over k in order. @pre m % 8 == 0.                                       */    \
  void DenseProduct(const float* a, int lda, const float* b, int ldb, float* c, int ldc, int m,  \
                    int k, int n);                                                               \
  /* c[n x n] (double, column-major, ldc) += the lower tiles of A A^T, A [n x k] float    */     \
  /* (column-major, lda); each element summed over k in float by one FMA chain. `work`    */     \
  /* holds GramWorkspace(n, k) floats.                                                     */    \
  int GramWorkspace(int n, int k);                                                               \
  void AddGramLower(const float* a, int lda, int n, int k, double* c, int ldc, float* work);     \
  /* The first nearest neuron to x on the transposed codebook wt [neurons x dims] into     */    \
  /* *nearest (FindBmu's), and the first nearest of those whose bit is set in `mask` (bit  */    \
  /* i % 64 of word i / 64) into *masked (FindBmuAmong's): one pass, FindBmu's FMA chain   */    \
  /* per lane, a group of neurons abandoned once none can win either. The distances of     */    \
  /* `guess` (any neuron) and `masked_guess` (a neuron of the mask) bound them from the    */    \
  /* start; no guess changes a result. @return false, the two unspecified, when a minimum  */    \
  /* is not finite (NaN or +inf distances).                                                */    \
  bool NearestAndMaskedNearest(const float* wt, int neurons, int dims, const float* x,           \
                               const std::uint64_t* mask, int guess, int masked_guess,           \
                               int* nearest, int* masked);                                       \
  /* NearestAndMaskedNearest of `queries` vectors, query q at x + q * x_stride with mask    */   \
  /* masks[q] and guesses[q], masked_guesses[q], into nearest[q], masked[q]; decided[q] its  */  \
  /* return value. Each codebook line is loaded once for up to 8 queries; every query gets  */   \
  /* the neurons of its own call.                                                          */    \
  void NearestAndMaskedNearestMany(const float* wt, int neurons, int dims, const float* x,       \
                                   int x_stride, int queries, const std::uint64_t* const* masks, \
                                   const int* guesses, const int* masked_guesses, int* nearest,  \
                                   int* masked, bool* decided);                                  \
  /* The nearest neurons alone (FindBmu's) of `queries` vectors, bounded by guesses[q]:    */    \
  /* decided[q] false where the minimum is not finite.                                     */    \
  void NearestNeuronsMany(const float* wt, int neurons, int dims, const float* x, int x_stride,  \
                          int queries, const int* guesses, int* nearest, bool* decided);

namespace v3 {
NICOBENCH_SIMD_KERNEL_DECLARATIONS
}  // namespace v3
namespace v4 {
NICOBENCH_SIMD_KERNEL_DECLARATIONS
}  // namespace v4

#undef NICOBENCH_SIMD_KERNEL_DECLARATIONS

}  // namespace nicobench::esn
