// The v3 copy of the online trainer's kernels (see online_kernels.h); plain C++ on a
// non-x86 build.
#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "core/som/online_kernels.h"

namespace nicobench::som::v3 {
#include "core/som/online_kernels.inc"
}  // namespace nicobench::som::v3
