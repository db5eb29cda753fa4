// The process's peak resident set size (Linux /proc/self/status: VmHWM, the high-water mark
// of VmRSS) and its reset, so that each stage of a run records its own peak.
//
// Reset writes "5" to /proc/self/clear_refs, which sets VmHWM back to the current RSS
// (Linux >= 4.0). Where that is refused (another OS, a restricted /proc), the mark keeps
// running from the process start; Reset then returns false and a caller says so.
#pragma once

#include <cstdint>

namespace nicobench::pipeline {

struct MemoryUsage {
  std::int64_t peak_bytes = 0;     // VmHWM
  std::int64_t current_bytes = 0;  // VmRSS
};

// Both figures, 0 when /proc/self/status cannot be read.
MemoryUsage ReadMemoryUsage();

// Sets the high-water mark to the current RSS. @return false if the kernel refused.
bool ResetPeakMemory();

}  // namespace nicobench::pipeline
