// Facts recorded in every result file: which code produced it, on what machine.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace nicobench {

// The git commit of the source tree this binary was built from ("<40 hex>", with "-dirty"
// when it had uncommitted changes), or "unknown" outside a git checkout. Recorded by CMake
// when configuring and before every build (cmake/NicobenchGitInfo.cmake), never asked of
// git at run time.
const std::string& GitCommit();

// The git tree hashes at HEAD of `paths` (directories relative to the source root, among
// those CMake records: sim, datasets, core/common) at build time, joined, or "" when any of
// them had uncommitted changes, is not recorded, or git was unavailable. Names the code a
// cached artefact (a generated dataset) was made by.
std::string SourceTreeHash(const std::vector<std::string>& paths);

// SourceTreeHash of the trees that decide what the generator writes: sim, datasets,
// core/common, and cmake/ (the compiler flags decide the floating point as much as the
// code). Names the code of a cached dataset or IK network ("" when unknown).
std::string GeneratorSourceTree();

// Data that ships with nicobench (the ESN grid files, the URDF), given relative to the
// source root: `path` itself when it is absolute or exists from the working directory
// (a user's own file), else the same path under the source root this binary was built
// from, so that the defaults work from any working directory.
std::filesystem::path InstalledDataPath(const std::filesystem::path& path);

// A short description of this machine: CPU model, logical cores, memory.
std::string MachineDescription();

}  // namespace nicobench
