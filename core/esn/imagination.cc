#include "core/esn/imagination.h"

#include <algorithm>

#include "core/common/check.h"

namespace nicobench::esn {
namespace {

std::vector<int> Collapse(const std::vector<int>& s) {
  std::vector<int> out;
  for (int v : s) {
    if (out.empty() || out.back() != v) out.push_back(v);
  }
  return out;
}

void Score(ImaginedRun& run, const std::vector<int>& truth) {
  run.steps_until_wrong = StepsUntilWrong(run.phase, truth);
  run.in_order_fraction = InOrderFraction(run.phase, truth);
}

}  // namespace

int StepsUntilWrong(const std::vector<int>& imagined, const std::vector<int>& truth) {
  NB_DEMAND(imagined.size() == truth.size());
  int k = 0;
  while (k < static_cast<int>(truth.size()) && imagined[k] == truth[k]) ++k;
  return k;
}

double InOrderFraction(const std::vector<int>& imagined, const std::vector<int>& truth) {
  NB_DEMAND(imagined.size() == truth.size());
  const std::vector<int> t = Collapse(truth), im = Collapse(imagined);
  if (t.empty()) return 0.0;
  // Longest common subsequence of the collapsed sequences (one row of the table at a time).
  std::vector<int> previous(im.size() + 1, 0), current(im.size() + 1, 0);
  for (int a : t) {
    for (std::size_t j = 1; j <= im.size(); ++j) {
      current[j] = a == im[j - 1] ? previous[j - 1] + 1 : std::max(previous[j], current[j - 1]);
    }
    std::swap(previous, current);
  }
  return static_cast<double>(previous[im.size()]) / static_cast<double>(t.size());
}

Imagination Imagine(const Reservoir& reservoir, const PrimitivePredictor& predictor,
                    const NeuronPhaseTable& phases, const MarkovChain& arm_chain,
                    const MarkovChain& hand_chain, ConstRef<MatrixXf> inputs,
                    const std::vector<int>& arm_bmu, const std::vector<int>& hand_bmu,
                    const std::vector<int>& truth_phase, int prefix) {
  const int steps = static_cast<int>(inputs.cols());
  NB_THROW_UNLESS(prefix >= 1 && prefix < steps, "imagine: prefix: expected 1.." << steps - 1
                                                                                 << " steps, got "
                                                                                 << prefix);
  NB_DEMAND(static_cast<int>(truth_phase.size()) == steps && inputs.rows() == reservoir.input_dims());
  const SomCodebook& arm = predictor.arm();
  const SomCodebook& hand = predictor.hand();
  const int d = predictor.target_dims();
  Imagination out;
  out.prefix = prefix;
  ReservoirState state(reservoir);
  for (int t = 0; t < prefix; ++t) state.Step(inputs.col(t));
  VectorXf u = inputs.col(prefix - 1);  // context rows stay at their last observed values
  VectorXf outputs(predictor.output_rows());
  int ma = arm_bmu[prefix - 1], mh = hand_bmu[prefix - 1];
  for (int t = prefix; t < steps; ++t) {
    predictor.Outputs(state.column(), reservoir.column_stride(), 1, outputs.data());
    int a = 0, h = 0;
    predictor.NearestBmus(outputs.data(), &a, &h);  // the h = 1 block
    out.esn.arm_bmu.push_back(a);
    out.esn.hand_bmu.push_back(h);
    out.esn.phase.push_back(phases.Dominant(a, h));
    u.head(arm.dims()) = arm.codebook.col(a);
    u.segment(arm.dims(), d - arm.dims()) = hand.codebook.col(h);
    state.Step(u);
    ma = arm_chain.Next(ma);
    mh = hand_chain.Next(mh);
    out.markov.arm_bmu.push_back(ma);
    out.markov.hand_bmu.push_back(mh);
    out.markov.phase.push_back(phases.Dominant(ma, mh));
  }
  const std::vector<int> truth(truth_phase.begin() + prefix, truth_phase.end());
  Score(out.esn, truth);
  Score(out.markov, truth);
  return out;
}

}  // namespace nicobench::esn
