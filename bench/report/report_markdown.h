// report.md: the human-readable report regenerated from results.json. It sets the paper's
// Tables 1-3, dataset and single-trial numbers side by side with this run's (paper, ours,
// difference), shows the figures inline, and lists throughput, scaling and stage times.
// Sections whose stage did not run say "not run"; missing values print as "-".
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace nicobench::report {

// A figure the report shows, by file name inside the figures directory.
struct ReportFigure {
  const char*
      section;  // the report section it appears in: features, som, esn, single_trial, throughput
  const char* file;     // e.g. "a_som_phase.png"
  const char* caption;  // what it shows (and the paper figure it mirrors)
};

// Every figure file name the report knows, in the order it shows them. The pipeline writes
// these names; RenderResultsFigures writes the ones derivable from results.json.
const std::vector<ReportFigure>& ReportFigures();

// The markdown text. Figures are linked as `figures_link/<file>`; a figure is shown when
// `figures_dir/<file>` exists on disk (figures_dir as given, relative to the working
// directory), otherwise its place says "not rendered". figures_link defaults to
// figures_dir. Never throws on missing or mistyped keys (it prints "-").
std::string RenderReportMarkdown(const nlohmann::json& results,
                                 const std::filesystem::path& figures_dir,
                                 const std::string& figures_link = "");

// Draws the figures that need only results.json into `figures_dir`: esn_pra.png (PRA per
// run and context, ours and the paper's) and scaling.png (2-vs-1-thread speed-up per
// stage). Returns the files written; a figure whose data is absent is skipped.
std::vector<std::filesystem::path> RenderResultsFigures(const nlohmann::json& results,
                                                        const std::filesystem::path& figures_dir);

// Writes `out_dir/report.md` atomically with figures from `out_dir/figures` (linked as
// "figures/..."). Returns the path written.
std::filesystem::path WriteReportMarkdown(const nlohmann::json& results,
                                          const std::filesystem::path& out_dir);

}  // namespace nicobench::report
