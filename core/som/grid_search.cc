#include "core/som/grid_search.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "core/common/check.h"
#include "core/som/som_trainer.h"

namespace nicobench::som {

std::vector<GridSearchRow> RunGridSearch(ConstRef<MatrixXf> samples,
                                         const metrics::SampleLabels& labels,
                                         const std::vector<std::pair<int, int>>& sizes,
                                         const SomConfig& base, const Parallelism& parallelism,
                                         const SequenceShare* share) {
  NB_THROW_UNLESS(!sizes.empty(), "som grid search: expected at least one grid size, got none");
  std::vector<GridSearchRow> table;
  for (const auto& [rows, cols] : sizes) {
    SomConfig config = base;
    config.rows = rows;
    config.cols = cols;
    config.sigma.start = std::max(1.0, std::max(rows, cols) / 2.0);
    config.record_history = false;
    const TrainedSom trained = TrainSom(samples, config, parallelism, share);
    const BmuResult bmus = FindBmus(trained.map, samples, parallelism, true);
    const metrics::SomReport report = metrics::EvaluateSom(trained.map, bmus, labels, share);
    GridSearchRow row;
    row.rows = rows;
    row.cols = cols;
    row.active = report.active;
    row.phase_purity = report.phase_purity;
    row.action_purity = report.action_purity;
    row.grasp_purity = report.grasp_purity;
    row.quantization_error = report.quantization_error;
    row.topographic_error = report.topographic_error;
    table.push_back(row);
  }
  return table;
}

std::string GridSearchTable(const std::vector<GridSearchRow>& rows) {
  std::ostringstream out;
  out << "| Grid | Active | Phase | Action | Grasp | QE | TE | Phase gain (pp) |\n"
      << "|---|---|---|---|---|---|---|---|\n";
  char line[256];
  for (const GridSearchRow& row : rows) {
    const double gain = rows.empty() ? 0 : 100.0 * (row.phase_purity - rows.front().phase_purity);
    std::snprintf(line, sizeof(line),
                  "| %dx%d | %.1f%% | %.1f%% | %.1f%% | %.1f%% | %.3f | %.3f | %+.1f |\n", row.rows,
                  row.cols, 100 * row.active, 100 * row.phase_purity, 100 * row.action_purity,
                  100 * row.grasp_purity, row.quantization_error, row.topographic_error, gain);
    out << line;
  }
  return out.str();
}

}  // namespace nicobench::som
