// Facts recorded in every result file: which code produced it, on what machine.
#pragma once

#include <string>

namespace nicobench {

// The git commit of the source tree ("<40 hex>", with "-dirty" when there are uncommitted
// changes), or "unknown" outside a git checkout. Computed once per process.
const std::string& GitCommit();

// A short description of this machine: CPU model, logical cores, memory.
std::string MachineDescription();

}  // namespace nicobench
