// Facts recorded in every result file: which code produced it, on what machine.
#pragma once

#include <string>
#include <vector>

namespace nicobench {

// The git commit of the source tree ("<40 hex>", with "-dirty" when there are uncommitted
// changes), or "unknown" outside a git checkout. Computed once per process.
const std::string& GitCommit();

// The git tree hashes of `paths` (directories relative to the source root) at HEAD,
// joined, or "" when any of them has uncommitted changes or git is unavailable. Names the
// code a cached artefact (a generated dataset) was made by.
std::string SourceTreeHash(const std::vector<std::string>& paths);

// A short description of this machine: CPU model, logical cores, memory.
std::string MachineDescription();

}  // namespace nicobench
