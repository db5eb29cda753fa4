#include "core/metrics/som_metrics.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/common/check.h"

namespace nicobench::metrics {

namespace {
void CheckBmu(int bmu, int num_neurons) {
  NB_THROW_UNLESS(bmu >= 0 && bmu < num_neurons,
                  "som bmu: expected a neuron in [0, " << num_neurons << "), got " << bmu);
}
}  // namespace

VectorXi BmuHitCounts(std::span<const int> bmu, int num_neurons) {
  NB_THROW_UNLESS(num_neurons >= 1, "som metrics: expected >= 1 neuron, got " << num_neurons);
  VectorXi hits = VectorXi::Zero(num_neurons);
  for (const int b : bmu) {
    CheckBmu(b, num_neurons);
    ++hits(b);
  }
  return hits;
}

double ActiveFraction(std::span<const int> bmu, int num_neurons) {
  const VectorXi hits = BmuHitCounts(bmu, num_neurons);
  return static_cast<double>((hits.array() > 0).count()) / num_neurons;
}

Eigen::MatrixXi NeuronLabelCounts(std::span<const int> bmu, std::span<const int> labels,
                                  int num_neurons, int num_labels) {
  NB_THROW_UNLESS(labels.size() == bmu.size(), "som labels: expected one label per sample ("
                                                   << bmu.size() << "), got " << labels.size());
  NB_THROW_UNLESS(num_neurons >= 1 && num_labels >= 1,
                  "som metrics: expected >= 1 neuron and >= 1 label, got "
                      << num_neurons << " neurons, " << num_labels << " labels");
  Eigen::MatrixXi counts = Eigen::MatrixXi::Zero(num_neurons, num_labels);
  for (std::size_t s = 0; s < bmu.size(); ++s) {
    CheckBmu(bmu[s], num_neurons);
    NB_THROW_UNLESS(labels[s] >= 0 && labels[s] < num_labels,
                    "som labels: expected a label in [0, " << num_labels << "), got " << labels[s]
                                                           << " at sample " << s);
    ++counts(bmu[s], labels[s]);
  }
  return counts;
}

DominantLabels DominantLabelsOf(const Eigen::MatrixXi& counts) {
  DominantLabels result;
  const Eigen::Index k = counts.rows();
  result.label = VectorXi::Constant(k, -1);
  result.purity = VectorXd::Constant(k, -1.0);
  for (Eigen::Index j = 0; j < k; ++j) {
    const int total = counts.row(j).sum();
    if (total == 0) continue;
    Eigen::Index best = 0;
    // maxCoeff returns the first maximum: ties go to the lowest label.
    const int top = counts.row(j).maxCoeff(&best);
    result.label(j) = static_cast<int>(best);
    result.purity(j) = static_cast<double>(top) / total;
  }
  return result;
}

double MeanPurity(const Eigen::MatrixXi& counts) {
  const DominantLabels dominant = DominantLabelsOf(counts);
  double sum = 0;
  int active = 0;
  for (Eigen::Index j = 0; j < dominant.purity.size(); ++j) {
    if (dominant.label(j) < 0) continue;
    sum += dominant.purity(j);
    ++active;
  }
  return active > 0 ? sum / active : 0.0;
}

double QuantizationError(const som::BmuResult& bmus) {
  return QuantizationError(bmus, WholeSequence(bmus.distance.size()));
}

double QuantizationError(const som::BmuResult& bmus, const SequenceShare& share) {
  if (share.total() == 0) return 0.0;
  double sum = 0.0;
  share.InOrder({&sum, 1}, [&](std::span<double> s) {
    for (Eigen::Index i = 0; i < bmus.distance.size(); ++i) {
      s[0] += static_cast<double>(bmus.distance(i));
    }
  });
  return sum / static_cast<double>(share.total());
}

double TopographicError(const som::SomGrid& grid, const som::BmuResult& bmus) {
  return TopographicError(grid, bmus, WholeSequence(bmus.bmu.size()));
}

double TopographicError(const som::SomGrid& grid, const som::BmuResult& bmus,
                        const SequenceShare& share) {
  const Eigen::Index n = bmus.bmu.size();
  NB_THROW_UNLESS(bmus.second.size() == n, "som topographic error: expected second BMUs for "
                                               << n << " samples, got " << bmus.second.size());
  std::int64_t errors = 0;
  for (Eigen::Index s = 0; s < n; ++s) {
    CheckBmu(bmus.bmu(s), grid.size());
    CheckBmu(bmus.second(s), grid.size());
    if (!grid.AreNeighbours(bmus.bmu(s), bmus.second(s))) ++errors;
  }
  share.SumCounts({&errors, 1});
  return share.total() == 0 ? 0.0
                            : static_cast<double>(errors) / static_cast<double>(share.total());
}

VectorXf UMatrix(const som::SomMap& map) {
  const som::SomGrid& grid = map.grid();
  VectorXf u = VectorXf::Zero(map.size());
  for (int j = 0; j < map.size(); ++j) {
    const int r = grid.Row(j);
    const int c = grid.Col(j);
    double sum = 0;
    int neighbours = 0;
    for (int rr = std::max(0, r - 1); rr <= std::min(grid.rows() - 1, r + 1); ++rr) {
      for (int cc = std::max(0, c - 1); cc <= std::min(grid.cols() - 1, c + 1); ++cc) {
        const int other = grid.Index(rr, cc);
        if (!grid.AreNeighbours(j, other)) continue;
        sum += (map.codebook().col(j) - map.codebook().col(other)).norm();
        ++neighbours;
      }
    }
    u(j) = neighbours > 0 ? static_cast<float>(sum / neighbours) : 0.0f;
  }
  return u;
}

SomReport EvaluateSom(const som::SomMap& map, ConstRef<MatrixXf> samples,
                      const SampleLabels& labels, const Parallelism& parallelism) {
  return EvaluateSom(map, som::FindBmus(map, samples, parallelism, true), labels);
}

namespace {
// Every holder's counts summed into `counts`.
template <typename Matrix>
void SumOverParts(Matrix* counts, const SequenceShare& share) {
  std::vector<std::int64_t> values(counts->data(), counts->data() + counts->size());
  share.SumCounts(values);
  for (Eigen::Index i = 0; i < counts->size(); ++i) {
    counts->data()[i] = static_cast<typename Matrix::Scalar>(values[static_cast<std::size_t>(i)]);
  }
}
}  // namespace

SomReport EvaluateSom(const som::SomMap& map, const som::BmuResult& bmus,
                      const SampleLabels& labels, const SequenceShare* parts) {
  const WholeSequence whole(bmus.bmu.size());
  const SequenceShare& share = parts != nullptr ? *parts : whole;
  const int k = map.size();
  const std::span<const int> bmu(bmus.bmu.data(), static_cast<std::size_t>(bmus.bmu.size()));
  SomReport report;
  report.neurons = k;
  report.hits = BmuHitCounts(bmu, k);
  report.phase_counts = NeuronLabelCounts(bmu, labels.phase, k, labels.num_phases);
  report.action_counts = NeuronLabelCounts(bmu, labels.action, k, labels.num_actions);
  report.grasp_counts = NeuronLabelCounts(bmu, labels.grasp, k, labels.num_grasps);
  SumOverParts(&report.hits, share);
  SumOverParts(&report.phase_counts, share);
  SumOverParts(&report.action_counts, share);
  SumOverParts(&report.grasp_counts, share);
  report.active_neurons = static_cast<int>((report.hits.array() > 0).count());
  report.active = static_cast<double>(report.active_neurons) / k;
  report.dominant_phase = DominantLabelsOf(report.phase_counts);
  report.dominant_action = DominantLabelsOf(report.action_counts);
  report.dominant_grasp = DominantLabelsOf(report.grasp_counts);
  report.phase_purity = MeanPurity(report.phase_counts);
  report.action_purity = MeanPurity(report.action_counts);
  report.grasp_purity = MeanPurity(report.grasp_counts);
  report.quantization_error = QuantizationError(bmus, share);
  report.topographic_error = k >= 2 ? TopographicError(map.grid(), bmus, share) : 0.0;
  report.u_matrix = UMatrix(map);
  return report;
}

}  // namespace nicobench::metrics
