// results.json: the raw record of one run (the contract other tools read). This file
// lists every documented key (ResultsKeys, mirrored by the table in results/README.md),
// fills `meta`, writes atomically and checks types and ranges.
//
// Conventions: fractions are in [0, 1], times in seconds, counts are integers. A stage
// that did not run leaves its section out; readers render it as "not run".
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace nicobench::report {

// One documented key. `path` uses the json_path syntax with "[]" for "every element"
// ("esn.runs[].pra") and "<stage>" for "every member" ("scaling.<stage>").
struct ResultsKey {
  const char* path;
  const char* type;  // string, integer, number, fraction, seconds, boolean, object, array, strings
  const char* unit;  // "" when none
  const char* meaning;
};

// Every key results.json may hold, in document order.
const std::vector<ResultsKey>& ResultsKeys();

// What the writer records about the run itself.
struct RunMeta {
  std::uint64_t seed = 0;
  int threads = 1;
  nlohmann::json config = nlohmann::json::object();  // the effective configuration
  double wall_seconds = 0.0;
};

// The `meta` object: git_commit, seed, threads, config, machine, wall_seconds, created_utc.
nlohmann::json MakeMeta(const RunMeta& run);

// Current UTC time as "YYYY-MM-DDTHH:MM:SSZ".
std::string UtcTimestamp();

// Sets results["meta"] = MakeMeta(run) and writes `results` (2-space indent, trailing
// newline) atomically to `path`. @throws InputError if it cannot be written.
void WriteResultsJson(const std::filesystem::path& path, nlohmann::json results,
                      const RunMeta& run);

// Reads a JSON file. @throws InputError "<path>: cannot read" or "<path>: not valid JSON:
// <parser message>".
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

// Problems with the keys that are present: wrong type, a fraction outside [0, 1], a
// negative time or count. Unknown and absent keys are not problems. Empty = valid.
std::vector<std::string> ValidateResults(const nlohmann::json& results);

// Documented keys (ResultsKeys paths) missing from `results`: absent, or absent from some
// element of an array or member of a "<stage>" object, or under an empty one. What a run
// that executed every stage must not leave out. Empty = complete.
std::vector<std::string> MissingResultsKeys(const nlohmann::json& results);

}  // namespace nicobench::report
