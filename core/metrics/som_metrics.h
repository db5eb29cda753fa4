// Map-quality metrics of the paper (Sec. 3) and the usual SOM diagnostics, computed
// from BMU assignments of the training windows.
//
// Definitions (paper Sec. 3, "To quantify map organisation"):
//   active             share of neurons that are the BMU of at least one sample;
//   purity (per kind)  for each active neuron, the share of its samples carrying its
//                      dominant label (ties: lowest label index), averaged over active
//                      neurons (unweighted);
//   quantization error mean Euclidean distance from each sample to its BMU;
//   topographic error  share of samples whose BMU and second BMU are not grid
//                      neighbours (8 cells rectangular, 6 hexagonal).
// All shares are fractions in [0, 1].
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/common/sequence_share.h"
#include "core/som/bmu_search.h"
#include "core/som/som_map.h"

namespace nicobench::metrics {

// Samples per neuron [K]. @throws InputError when a BMU is outside [0, num_neurons).
VectorXi BmuHitCounts(std::span<const int> bmu, int num_neurons);

// Share of neurons with at least one sample. @throws InputError when num_neurons < 1.
double ActiveFraction(std::span<const int> bmu, int num_neurons);

// Per-neuron label histogram: counts(k, l) = samples with BMU k and label l,
// [num_neurons x num_labels].
// @throws InputError when sizes differ, or a BMU or label is out of range.
Eigen::MatrixXi NeuronLabelCounts(std::span<const int> bmu, std::span<const int> labels,
                                  int num_neurons, int num_labels);

// Dominant label of each neuron and its share of that neuron's samples; -1 for both on
// dead neurons (no samples). Ties go to the lowest label index.
struct DominantLabels {
  VectorXi label;   // [K], -1 for dead neurons
  VectorXd purity;  // [K], in (0, 1], -1 for dead neurons
};
DominantLabels DominantLabelsOf(const Eigen::MatrixXi& counts);

// Mean of DominantLabelsOf(counts).purity over active neurons; 0 when none is active.
double MeanPurity(const Eigen::MatrixXi& counts);

// Mean of bmus.distance (summed in sample order); 0 for no samples.
double QuantizationError(const som::BmuResult& bmus);
// The same over samples held in parts: `bmus` are this holder's part of `share`.
double QuantizationError(const som::BmuResult& bmus, const SequenceShare& share);

// @throws InputError when bmus.second is empty but bmus.bmu is not (needs K >= 2).
double TopographicError(const som::SomGrid& grid, const som::BmuResult& bmus);
double TopographicError(const som::SomGrid& grid, const som::BmuResult& bmus,
                        const SequenceShare& share);

// U-matrix: per neuron, the mean Euclidean distance from its weight vector to those of
// its grid neighbours [K], row-major over the grid.
VectorXf UMatrix(const som::SomMap& map);

// Labels of the training windows, one per sample (0-based indices into the vocabulary).
struct SampleLabels {
  std::span<const int> phase;   // 27 phases
  std::span<const int> action;  // 7 actions
  std::span<const int> grasp;   // 6 grasp labels
  int num_phases = 27;
  int num_actions = 7;
  int num_grasps = 6;
};

// Everything a map reports, plus the per-neuron data the figures need.
struct SomReport {
  int neurons = 0;
  int active_neurons = 0;
  double active = 0;  // share of neurons that are the BMU of >= 1 sample
  double phase_purity = 0;
  double action_purity = 0;
  double grasp_purity = 0;
  double quantization_error = 0;
  double topographic_error = 0;
  Eigen::MatrixXi phase_counts;   // [K x num_phases]
  Eigen::MatrixXi action_counts;  // [K x num_actions]
  Eigen::MatrixXi grasp_counts;   // [K x num_grasps]
  DominantLabels dominant_phase;
  DominantLabels dominant_action;
  DominantLabels dominant_grasp;
  VectorXi hits;      // [K] samples per neuron
  VectorXf u_matrix;  // [K]
};

// BMU search on `samples` [d x n] plus every metric above.
// @throws InputError on a dimension or label-count mismatch.
SomReport EvaluateSom(const som::SomMap& map, ConstRef<MatrixXf> samples,
                      const SampleLabels& labels, const Parallelism& parallelism);
// The same from an existing BMU result for those samples. With `share`, `bmus` and
// `labels` are this holder's part of the samples, and every holder gets the report of the
// whole sequence.
SomReport EvaluateSom(const som::SomMap& map, const som::BmuResult& bmus,
                      const SampleLabels& labels, const SequenceShare* share = nullptr);

}  // namespace nicobench::metrics
