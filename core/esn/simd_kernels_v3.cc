// The v3 copy of the dispatched kernels (see simd_kernels.h).
#include <immintrin.h>

#include "core/esn/simd_kernels.h"

namespace nicobench::esn::v3 {
#if defined(__AVX2__) && defined(__FMA__)
#include "core/esn/simd_kernels.inc"
#endif
}  // namespace nicobench::esn::v3
