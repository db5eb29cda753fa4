// The v4 copy of the dispatched kernels (see simd_kernels.h).
// Compiled with -march=x86-64-v4 (core/esn/CMakeLists.txt), without the precompiled header.
#include <immintrin.h>

#include "core/esn/simd_kernels.h"

namespace nicobench::esn::v4 {
#include "core/esn/simd_kernels.inc"
}  // namespace nicobench::esn::v4
