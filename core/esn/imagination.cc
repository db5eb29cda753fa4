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

// The greedy Markov rollout from the last observed BMUs, one per imagined step.
void MarkovRollout(const MarkovChain& arm_chain, const MarkovChain& hand_chain,
                   const NeuronPhaseTable& phases, int arm_start, int hand_start, int steps,
                   ImaginedRun* run) {
  int ma = arm_start, mh = hand_start;
  for (int k = 0; k < steps; ++k) {
    ma = arm_chain.Next(ma);
    mh = hand_chain.Next(mh);
    run->arm_bmu.push_back(ma);
    run->hand_bmu.push_back(mh);
    run->phase.push_back(phases.Dominant(ma, mh));
  }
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
  }
  MarkovRollout(arm_chain, hand_chain, phases, arm_bmu[prefix - 1], hand_bmu[prefix - 1],
                steps - prefix, &out.markov);
  const std::vector<int> truth(truth_phase.begin() + prefix, truth_phase.end());
  Score(out.esn, truth);
  Score(out.markov, truth);
  return out;
}

std::vector<Imagination> ImagineMany(const Reservoir& reservoir,
                                     const PrimitivePredictor& predictor,
                                     const NeuronPhaseTable& phases,
                                     const MarkovChain& arm_chain, const MarkovChain& hand_chain,
                                     std::span<const ImaginationTrial> trials, int prefix,
                                     int batch_size, const Parallelism& parallelism) {
  NB_DEMAND(batch_size >= 1);
  const auto steps_of = [&](int i) { return static_cast<int>(trials[i].inputs->cols()); };
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const int steps = steps_of(static_cast<int>(i));
    NB_THROW_UNLESS(prefix >= 1 && prefix < steps, "imagine: prefix: expected 1.."
                                                       << steps - 1 << " steps, got " << prefix);
    NB_DEMAND(static_cast<int>(trials[i].truth_phase->size()) == steps &&
              trials[i].inputs->rows() == reservoir.input_dims());
  }
  // Longest first (ties by index): the trials still running are a prefix of a batch.
  std::vector<int> order(trials.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return steps_of(a) > steps_of(b); });
  const int batches = static_cast<int>((order.size() + batch_size - 1) / batch_size);
  const SomCodebook& arm = predictor.arm();
  const SomCodebook& hand = predictor.hand();
  const int stride = reservoir.column_stride();
  const int input_row = reservoir.input_row();
  const int dims = reservoir.input_dims();
  std::vector<Imagination> out(trials.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(parallelism.num_threads())
  for (int b = 0; b < batches; ++b) {
    const int begin = b * batch_size;
    const int size = std::min(batch_size, static_cast<int>(order.size()) - begin);
    const int* members = order.data() + begin;
    MatrixXf z(stride, size);
    VectorXf workspace(reservoir.workspace_floats(size));
    MatrixXf outputs(predictor.output_rows(), size);
    reservoir.ResetColumns(z.data(), size);
    for (int j = 0; j < size; ++j) out[members[j]].prefix = prefix;
    int active = size;
    for (int t = 0;; ++t) {
      while (active > 0 && steps_of(members[active - 1]) <= t) --active;
      if (active == 0) break;
      if (t < prefix) {
        for (int j = 0; j < active; ++j) {
          std::copy_n(trials[members[j]].inputs->col(t).data(), dims,
                      z.data() + static_cast<long>(j) * stride + input_row);
        }
      } else {
        // The h = 1 prediction of every running trial becomes its next BMU input; the
        // context rows keep their last observed values.
        predictor.Outputs(z.data(), stride, active, outputs.data());
        for (int j = 0; j < active; ++j) {
          int a = 0, h = 0;
          predictor.NearestBmus(outputs.col(j).data(), &a, &h);
          ImaginedRun& run = out[members[j]].esn;
          run.arm_bmu.push_back(a);
          run.hand_bmu.push_back(h);
          run.phase.push_back(phases.Dominant(a, h));
          float* u = z.data() + static_cast<long>(j) * stride + input_row;
          std::copy_n(trials[members[j]].inputs->col(prefix - 1).data(), dims, u);
          std::copy_n(arm.codebook.col(a).data(), arm.dims(), u);
          std::copy_n(hand.codebook.col(h).data(), hand.dims(), u + arm.dims());
        }
      }
      reservoir.AdvanceColumns(z.data(), active, workspace.data());
    }
  }
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const ImaginationTrial& trial = trials[i];
    const int steps = steps_of(static_cast<int>(i));
    MarkovRollout(arm_chain, hand_chain, phases, (*trial.arm_bmu)[prefix - 1],
                  (*trial.hand_bmu)[prefix - 1], steps - prefix, &out[i].markov);
    const std::vector<int> truth(trial.truth_phase->begin() + prefix, trial.truth_phase->end());
    Score(out[i].esn, truth);
    Score(out[i].markov, truth);
  }
  return out;
}

}  // namespace nicobench::esn
