#include "bench/pipeline/esn_grid.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "bench/report/json_text.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/input_file.h"

namespace nicobench::pipeline {
namespace {

using nlohmann::json;

void RejectUnknownKeys(const json& object, const std::set<std::string>& known,
                       std::string_view file, const std::string& where) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    NB_THROW_UNLESS(known.count(it.key()) == 1,
                    file << ": " << where << it.key() << ": unknown key");
  }
}

double GetNumber(const json& object, const char* key, double fallback, std::string_view file,
                 const std::string& where) {
  if (!object.contains(key)) return fallback;
  const json& v = object.at(key);
  NB_THROW_UNLESS(v.is_number(),
                  file << ": " << where << key << ": expected a number, got " << v.dump());
  return v.get<double>();
}

int GetInt(const json& object, const char* key, int fallback, int min, int max,
           std::string_view file, const std::string& where) {
  if (!object.contains(key)) return fallback;
  const json& v = object.at(key);
  NB_THROW_UNLESS(v.is_number_integer() && v.get<long long>() >= min && v.get<long long>() <= max,
                  file << ": " << where << key << ": expected an integer in " << min << ".." << max
                       << ", got " << v.dump());
  return v.get<int>();
}

std::vector<esn::Context> ParseContexts(const json& j, std::string_view file) {
  if (!j.contains("contexts")) {
    return std::vector<esn::Context>(std::begin(esn::kAllContexts), std::end(esn::kAllContexts));
  }
  NB_THROW_UNLESS(j["contexts"].is_array() && !j["contexts"].empty(),
                  file << ": contexts: expected a non-empty list");
  std::vector<esn::Context> contexts;
  for (std::size_t i = 0; i < j["contexts"].size(); ++i) {
    const json& c = j["contexts"][i];
    const std::string where = std::string(file) + ": contexts[" + std::to_string(i) + "]";
    NB_THROW_UNLESS(c.is_string(), where << ": expected a string, got " << c.dump());
    contexts.push_back(esn::ParseContext(c.get<std::string>(), where));
  }
  return contexts;
}

// runs[i]; the grid-wide input scaling and connectivity are the defaults of its own.
EsnRunSpec ParseRun(const json& r, std::size_t i, const EsnGrid& g, double input_scaling,
                    double connectivity, std::string_view file) {
  const std::string where = "runs[" + std::to_string(i) + "].";
  NB_THROW_UNLESS(r.is_object(), file << ": runs[" << i << "]: expected an object");
  RejectUnknownKeys(
      r, {"name", "units", "spectral_radius", "leak", "lambda", "input_scaling", "connectivity"},
      file, where);
  for (const char* key : {"name", "units", "spectral_radius", "leak", "lambda"}) {
    NB_THROW_UNLESS(r.contains(key), file << ": " << where << key << ": missing");
  }
  EsnRunSpec spec;
  NB_THROW_UNLESS(r["name"].is_string() && !r["name"].get<std::string>().empty(),
                  file << ": " << where << "name: expected a non-empty string");
  spec.name = r["name"].get<std::string>();
  spec.reservoir.units = GetInt(r, "units", 0, 1, 20000, file, where);
  spec.reservoir.spectral_radius = GetNumber(r, "spectral_radius", 0, file, where);
  spec.reservoir.leak = GetNumber(r, "leak", 0, file, where);
  spec.reservoir.input_scaling = GetNumber(r, "input_scaling", input_scaling, file, where);
  spec.reservoir.connectivity = GetNumber(r, "connectivity", connectivity, file, where);
  spec.lambda = GetNumber(r, "lambda", 0, file, where);
  NB_THROW_UNLESS(spec.lambda >= 0.0,
                  file << ": " << where << "lambda: expected >= 0, got " << spec.lambda);
  spec.reservoir.seed = g.seed;
  spec.reservoir.run_index = i;
  try {
    esn::ValidateReservoirConfig(spec.reservoir);
  } catch (const InputError& e) {
    // The reservoir's own messages say "reservoir.<key>"; in a grid file the key is
    // directly in the run.
    std::string what = e.what();
    const std::string prefix = "reservoir.";
    if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
    throw InputError(std::string(file) + ": " + where + what);
  }
  return spec;
}

// The named run, or by default the first run with 300 units, else the first run.
std::string SingleTrialRun(const json& j, const std::vector<EsnRunSpec>& runs,
                           std::string_view file) {
  if (j.contains("single_trial_run")) {
    const json& name = j["single_trial_run"];
    const bool known =
        name.is_string() && std::any_of(runs.begin(), runs.end(), [&](const EsnRunSpec& r) {
          return r.name == name.get<std::string>();
        });
    NB_THROW_UNLESS(known,
                    file << ": single_trial_run: expected the name of a run, got " << name.dump());
    return name.get<std::string>();
  }
  for (const EsnRunSpec& r : runs) {
    if (r.reservoir.units == 300) return r.name;
  }
  return runs.front().name;
}

}  // namespace

EsnGrid ParseEsnGrid(const json& j, std::string_view file) {
  NB_THROW_UNLESS(j.is_object(), file << ": expected a JSON object at the top level");
  RejectUnknownKeys(j,
                    {"description", "seed", "stride", "warmup_steps", "train_fraction",
                     "batch_size", "readout_bias", "units_side_by_side", "input_scaling",
                     "connectivity", "contexts", "single_trial_run", "runs", "maps", "som_input"},
                    file, "");
  EsnGrid g;
  if (j.contains("description")) {
    NB_THROW_UNLESS(j["description"].is_string(), file << ": description: expected a string");
    g.description = j["description"].get<std::string>();
  }
  if (j.contains("seed")) {
    NB_THROW_UNLESS(j["seed"].is_number_unsigned(),
                    file << ": seed: expected a non-negative integer, got " << j["seed"].dump());
    g.seed = j["seed"].get<std::uint64_t>();
  }
  g.stride = GetInt(j, "stride", g.stride, 1, 600, file, "");
  g.warmup_steps = GetInt(j, "warmup_steps", g.warmup_steps, 0, 10000, file, "");
  g.batch_size = GetInt(j, "batch_size", g.batch_size, 1, 100000, file, "");
  g.train_fraction = GetNumber(j, "train_fraction", g.train_fraction, file, "");
  NB_THROW_UNLESS(g.train_fraction > 0.0 && g.train_fraction < 1.0,
                  file << ": train_fraction: expected in (0, 1), got " << g.train_fraction);
  if (j.contains("readout_bias")) {
    NB_THROW_UNLESS(
        j["readout_bias"].is_boolean(),
        file << ": readout_bias: expected true or false, got " << j["readout_bias"].dump());
    g.readout_bias = j["readout_bias"].get<bool>();
  }
  if (j.contains("units_side_by_side")) {
    NB_THROW_UNLESS(j["units_side_by_side"].is_boolean(),
                    file << ": units_side_by_side: expected true or false, got "
                         << j["units_side_by_side"].dump());
    g.units_side_by_side = j["units_side_by_side"].get<bool>();
  }
  const double input_scaling = GetNumber(j, "input_scaling", 0.5, file, "");
  const double connectivity = GetNumber(j, "connectivity", 0.1, file, "");
  g.contexts = ParseContexts(j, file);
  NB_THROW_UNLESS(j.contains("runs") && j["runs"].is_array() && !j["runs"].empty(),
                  file << ": runs: expected a non-empty list of runs");
  std::set<std::string> names;
  for (std::size_t i = 0; i < j["runs"].size(); ++i) {
    g.runs.push_back(ParseRun(j["runs"][i], i, g, input_scaling, connectivity, file));
    NB_THROW_UNLESS(names.insert(g.runs.back().name).second, file << ": runs[" << i << "].name: '"
                                                                  << g.runs.back().name
                                                                  << "' is used twice");
  }
  g.single_trial_run = SingleTrialRun(j, g.runs, file);
  for (const char* key : {"maps", "som_input"}) {
    if (!j.contains(key)) continue;
    NB_THROW_UNLESS(j[key].is_string(), file << ": " << key << ": expected a string, got "
                                             << j[key].dump());
    const std::string where = std::string(file) + ": " + key;
    if (std::string(key) == "maps") {
      g.input.maps = esn::ParseMapSet(j[key].get<std::string>(), where);
    } else {
      g.input.som_input = esn::ParseSomInput(j[key].get<std::string>(), where);
    }
  }
  return g;
}

void ReseedEsnGrid(EsnGrid& grid, std::uint64_t seed) {
  grid.seed = seed;
  for (EsnRunSpec& run : grid.runs) run.reservoir.seed = seed;
}

EsnGrid LoadEsnGrid(const std::filesystem::path& given) {
  // The shipped grids (bench/configs/) are found from any working directory.
  const std::filesystem::path path = InstalledDataPath(given);
  const std::string text = ReadInputFile(path, "an ESN grid file (JSON)");
  return ParseEsnGrid(report::ParseJsonText(text, path.string()), path.string());
}

json EsnGridToJson(const EsnGrid& g) {
  json runs = json::array();
  for (const EsnRunSpec& r : g.runs) {
    runs.push_back({{"name", r.name},
                    {"units", r.reservoir.units},
                    {"spectral_radius", r.reservoir.spectral_radius},
                    {"leak", r.reservoir.leak},
                    {"lambda", r.lambda},
                    {"input_scaling", r.reservoir.input_scaling},
                    {"connectivity", r.reservoir.connectivity}});
  }
  json contexts = json::array();
  for (esn::Context c : g.contexts) contexts.push_back(std::string(esn::ContextName(c)));
  json out = {{"description", g.description},
              {"seed", g.seed},
              {"stride", g.stride},
              {"warmup_steps", g.warmup_steps},
              {"train_fraction", g.train_fraction},
              {"batch_size", g.batch_size},
              {"readout_bias", g.readout_bias},
              {"contexts", contexts},
              {"single_trial_run", g.single_trial_run},
              {"runs", runs}};
  if (!g.units_side_by_side) out["units_side_by_side"] = false;
  // Ablation keys only when set, so the paper's grid writes the same file as before.
  if (!g.input.IsDefault()) {
    out["maps"] = std::string(esn::MapSetName(g.input.maps));
    out["som_input"] = std::string(esn::SomInputName(g.input.som_input));
  }
  return out;
}

}  // namespace nicobench::pipeline
