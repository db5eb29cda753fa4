#include "bench/pipeline/memory_high_water.h"

#include <fstream>
#include <sstream>
#include <string>

namespace nicobench::pipeline {

MemoryUsage ReadMemoryUsage() {
  MemoryUsage usage;
  std::ifstream status("/proc/self/status");
  std::string line;
  // Lines such as "VmHWM:    123456 kB".
  while (std::getline(status, line)) {
    const bool peak = line.rfind("VmHWM:", 0) == 0;
    const bool current = line.rfind("VmRSS:", 0) == 0;
    if (!peak && !current) continue;
    std::istringstream fields(line.substr(6));
    std::int64_t kib = 0;
    fields >> kib;
    (peak ? usage.peak_bytes : usage.current_bytes) = kib * 1024;
  }
  return usage;
}

bool ResetPeakMemory() {
  std::ofstream clear("/proc/self/clear_refs");
  if (!clear) return false;
  clear << "5";
  clear.flush();
  if (!clear) return false;
  // Refused silently on some kernels: the mark must now be the current RSS (or below).
  const MemoryUsage after = ReadMemoryUsage();
  return after.peak_bytes > 0 && after.peak_bytes <= after.current_bytes + (1 << 20);
}

}  // namespace nicobench::pipeline
