// The v4 copy of the dispatched kernels (see simd_kernels.h).
// Compiled with -march=x86-64-v4 (core/esn/CMakeLists.txt), without the precompiled header.
#include <immintrin.h>

#include "core/esn/simd_kernels.h"

// GCC 12 reports the deliberately undefined operands of its own AVX-512 intrinsics
// (_mm512_undefined_pd inside _mm512_cvtps_pd and the casts) as maybe-uninitialized.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace nicobench::esn::v4 {
#include "core/esn/simd_kernels.inc"
}  // namespace nicobench::esn::v4
