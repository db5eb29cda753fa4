// The v4 copy of the online trainer's kernels (see online_kernels.h).
// Compiled with -march=x86-64-v4 (core/som/CMakeLists.txt), without the precompiled header.
#include <immintrin.h>

#include "core/som/online_kernels.h"

// GCC 12 reports the deliberately undefined operands of its own AVX-512 intrinsics
// (inside _mm512_min_ps and _mm512_reduce_min_ps) as maybe-uninitialized.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace nicobench::som::v4 {
#include "core/som/online_kernels.inc"
}  // namespace nicobench::som::v4
