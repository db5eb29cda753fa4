#include "core/common/build_info.h"

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "core/common/git_info.h"
#include "core/common/parallelism.h"

#ifndef NICOBENCH_SOURCE_DIR
#error "NICOBENCH_SOURCE_DIR must be defined by the build"
#endif

namespace nicobench {

const std::string& GitCommit() {
  static const std::string commit = git_info::kCommit;
  return commit;
}

std::string SourceTreeHash(const std::vector<std::string>& paths) {
  std::string joined;
  for (const std::string& path : paths) {
    std::string hash;
    for (const git_info::SourceTree& tree : git_info::kSourceTrees) {
      if (path == tree.path) hash = tree.hash;
    }
    if (hash.empty()) return "";
    joined += hash + " ";
  }
  return joined;
}

std::string GeneratorSourceTree() {
  return SourceTreeHash({"sim", "datasets", "core/common", "cmake"});
}

std::string MachineDescription() {
  std::string cpu = "unknown CPU";
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  const double gib = static_cast<double>(pages) * static_cast<double>(page_size) / (1 << 30);
  std::ostringstream out;
  out.precision(3);
  out << cpu << ", " << HardwareThreads() << " logical cores, " << gib << " GiB";
  return out.str();
}

std::filesystem::path InstalledDataPath(const std::filesystem::path& path) {
  std::error_code error;
  if (path.empty() || path.is_absolute() || std::filesystem::exists(path, error)) return path;
  const std::filesystem::path installed = std::filesystem::path(NICOBENCH_SOURCE_DIR) / path;
  return std::filesystem::exists(installed, error) ? installed : path;
}

}  // namespace nicobench
