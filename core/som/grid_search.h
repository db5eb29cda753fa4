// The grid search behind the choice of map sizes (paper Sec. 3: growing the A-SOM from
// 25x25 to 35x35 gained 5.5 points of phase purity at 90 % active neurons).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/metrics/som_metrics.h"
#include "core/som/bmu_search.h"
#include "core/som/som_config.h"

namespace nicobench::som {

struct GridSearchRow {
  int rows = 0;
  int cols = 0;
  double active = 0;  // share of neurons that are the BMU of >= 1 sample
  double phase_purity = 0;
  double action_purity = 0;
  double grasp_purity = 0;
  double quantization_error = 0;
  double topographic_error = 0;
};

// Trains one map per (rows, cols) with `base` (its grid replaced, and sigma.start reset
// to max(rows, cols) / 2 as in DefaultSomConfig) and evaluates it on the training
// samples. @param samples [d x n]; labels one per sample. @param share  samples (and
// labels) held in parts, as TrainSom; every holder gets the whole table.
// @throws InputError for an empty size list, a bad size, or bad samples/labels.
std::vector<GridSearchRow> RunGridSearch(ConstRef<MatrixXf> samples,
                                         const metrics::SampleLabels& labels,
                                         const std::vector<std::pair<int, int>>& sizes,
                                         const SomConfig& base, const Parallelism& parallelism,
                                         const SequenceShare* share = nullptr);

// A Markdown table: grid, active share, phase/action/grasp purity (%), QE, TE, and the
// phase-purity gain in points over the first row.
std::string GridSearchTable(const std::vector<GridSearchRow>& rows);

}  // namespace nicobench::som
