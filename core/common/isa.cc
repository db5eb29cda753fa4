#include "core/common/isa.h"

#include <cstdlib>
#include <string_view>

#include "core/common/check.h"

namespace nicobench {

bool CpuHasV4() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl");
#else
  return false;
#endif
}

bool BuildHasV4Kernels() {
#if defined(NICOBENCH_HAVE_V4_KERNELS)
  return true;
#else
  return false;
#endif
}

namespace {

Isa DecideIsa() {
  const char* forced = std::getenv("NICOBENCH_ISA");
  if (forced == nullptr || *forced == '\0') {
    return CpuHasV4() && BuildHasV4Kernels() ? Isa::kV4 : Isa::kV3;
  }
  const std::string_view value(forced);
  NB_THROW_UNLESS(value == "v3" || value == "v4",
                  "NICOBENCH_ISA: expected v3 or v4, got '" << value << "'");
  if (value == "v3") return Isa::kV3;
  NB_THROW_UNLESS(BuildHasV4Kernels(),
                  "NICOBENCH_ISA: v4 requested, but this build has no x86-64-v4 kernels");
  NB_THROW_UNLESS(CpuHasV4(), "NICOBENCH_ISA: v4 requested, but this CPU lacks AVX-512 "
                              "(F, BW, CD, DQ, VL)");
  return Isa::kV4;
}

}  // namespace

Isa ActiveIsa() {
  static const Isa isa = DecideIsa();
  return isa;
}

const char* IsaName(Isa isa) { return isa == Isa::kV4 ? "v4" : "v3"; }

}  // namespace nicobench
