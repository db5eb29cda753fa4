// nicobench codebook --som DIR --map arm|hand [--export-windows FILE] [--export-init FILE]
//                    [--export-codebook FILE] [--score FILE] [--threads T]
// One map of som.h5 (nicobench som, or a reproduce run's som/) as plain text, for other SOM
// implementations run on the same data (scripts/peers), and their codebooks scored by our
// own metrics:
//   --export-windows  the map's stored training windows (z-scored), one window a line
//   --export-init     the initial codebook our trainer starts from (the map's stored
//                     configuration: size, initialisation, seed), one neuron a line
//   --export-codebook the trained codebook of som.h5, one neuron a line
//   --score           reads a codebook, one neuron a line in our order (neuron k at grid row
//                     k / cols, column k % cols; kohonen's unit order on a rectangular
//                     xdim = cols grid), and prints QE, TE, active neurons and the purities of
//                     the stored windows on it as JSON (core/metrics/som_metrics.h)
// Files are comma-separated decimal floats, no header, 9 significant digits.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench/cli/subcommand.h"
#include "core/common/check.h"
#include "core/common/eigen_types.h"
#include "core/common/output_file.h"
#include "core/common/parallelism.h"
#include "core/metrics/som_metrics.h"
#include "core/som/som_init.h"
#include "datasets/som_file.h"

namespace nicobench::cli {
namespace {

struct CodebookOptions {
  std::string som_dir, map = "arm";
  std::string export_windows, export_init, export_codebook, score;
  int threads = 0;
};

// Rows of `m`'s columns (one sample or neuron a line).
void WriteColumns(const std::filesystem::path& path, const MatrixXf& m) {
  std::string text;
  char cell[32];
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      std::snprintf(cell, sizeof cell, i == 0 ? "%.9g" : ",%.9g", static_cast<double>(m(i, j)));
      text += cell;
    }
    text += '\n';
  }
  WriteFileAtomically(path, text);
}

// [dims x lines] from a file of `lines` lines of `dims` comma-separated numbers.
MatrixXf ReadColumns(const std::filesystem::path& path, int dims, int lines) {
  std::ifstream in(path);
  NB_THROW_UNLESS(in, path.string() << ": expected a readable codebook file");
  MatrixXf m(dims, lines);
  std::string line;
  int k = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    NB_THROW_UNLESS(k < lines, path.string() << ": expected " << lines << " lines (neurons)");
    std::istringstream fields(line);
    std::string field;
    int i = 0;
    while (std::getline(fields, field, ',')) {
      NB_THROW_UNLESS(i < dims, path.string() << ": line " << k + 1 << ": expected " << dims
                                              << " values");
      try {
        m(i, k) = std::stof(field);
      } catch (const std::exception&) {
        NB_THROW_UNLESS(false, path.string() << ": line " << k + 1 << ": expected a number, got '"
                                             << field << "'");
      }
      ++i;
    }
    NB_THROW_UNLESS(i == dims, path.string() << ": line " << k + 1 << ": expected " << dims
                                             << " values, got " << i);
    ++k;
  }
  NB_THROW_UNLESS(k == lines, path.string() << ": expected " << lines << " lines (neurons), got "
                                            << k);
  return m;
}

void Run(const CodebookOptions& o) {
  const Parallelism parallelism(o.threads);
  const std::filesystem::path som_path = std::filesystem::path(o.som_dir) / "som.h5";
  const datasets::StoredSom stored = datasets::ReadSomFileMap(som_path, o.map);
  NB_THROW_UNLESS(stored.windows.cols() > 0,
                  som_path.string() << ": /" << o.map << ": expected stored training windows");
  if (!o.export_windows.empty()) WriteColumns(o.export_windows, stored.windows);
  if (!o.export_init.empty()) {
    WriteColumns(o.export_init,
                 som::InitialMap(stored.config, stored.windows, parallelism).codebook());
  }
  if (!o.export_codebook.empty()) WriteColumns(o.export_codebook, stored.map.codebook());
  if (o.score.empty()) return;
  const som::SomMap map(stored.config.grid(),
                        ReadColumns(o.score, static_cast<int>(stored.windows.rows()),
                                    stored.config.rows * stored.config.cols));
  metrics::SampleLabels labels;
  labels.phase = stored.window_phase;
  labels.action = stored.window_action;
  labels.grasp = stored.window_grasp;
  const metrics::SomReport r = metrics::EvaluateSom(map, stored.windows, labels, parallelism);
  const nlohmann::json j = {{"map", o.map},
                            {"codebook", o.score},
                            {"rows", stored.config.rows},
                            {"cols", stored.config.cols},
                            {"windows", stored.windows.cols()},
                            {"quantization_error", r.quantization_error},
                            {"topographic_error", r.topographic_error},
                            {"active", r.active},
                            {"phase_purity", r.phase_purity},
                            {"action_purity", r.action_purity},
                            {"grasp_purity", r.grasp_purity}};
  std::cout << j.dump() << "\n";
}

}  // namespace

void AddCodebookCommand(CLI::App& app, CommandContext& /*context*/) {
  auto o = std::make_shared<CodebookOptions>();
  CLI::App* sub = app.add_subcommand(
      "codebook", "export a map's windows or initial codebook; score another codebook with our metrics");
  sub->add_option("--som", o->som_dir, "directory with som.h5 (nicobench som)")->required();
  sub->add_option("--map", o->map, "arm or hand")
      ->check(CLI::IsMember({"arm", "hand"}))
      ->capture_default_str();
  sub->add_option("--export-windows", o->export_windows, "write the training windows here");
  sub->add_option("--export-init", o->export_init, "write our initial codebook here");
  sub->add_option("--export-codebook", o->export_codebook, "write the trained codebook here");
  sub->add_option("--score", o->score, "score this codebook file (JSON on stdout)");
  sub->add_option("--threads", o->threads, "OpenMP threads (0 = all)")->capture_default_str();
  sub->callback([o] { Run(*o); });
}

}  // namespace nicobench::cli
