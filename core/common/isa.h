// The instruction set of the run-time dispatched kernels (core/esn/simd_kernels.h).
//
// The build targets x86-64-v3 (AVX2/FMA); a few hot kernels are compiled a second time for
// x86-64-v4 (AVX-512 F/BW/CD/DQ/VL) and picked at run time, so one binary runs on any
// v3 host and uses AVX-512 where the CPU has it. NICOBENCH_ISA=v3|v4 in the environment
// forces one (for side-by-side measurements and the v3/v4 agreement check).
#pragma once

namespace nicobench {

enum class Isa { kV3, kV4 };

// Whether this CPU runs x86-64-v4 code (AVX-512 F, BW, CD, DQ and VL).
bool CpuHasV4();

// The ISA the dispatched kernels use, decided once per process: NICOBENCH_ISA if set, else
// v4 when the CPU has it and this build carries v4 kernels, else v3.
// @throws InputError when NICOBENCH_ISA is not v3 or v4, or asks for v4 on a CPU without it.
Isa ActiveIsa();

// "v3" or "v4".
const char* IsaName(Isa isa);

// Whether this build compiled the v4 kernels (x86-64 with GCC or Clang).
bool BuildHasV4Kernels();

}  // namespace nicobench
