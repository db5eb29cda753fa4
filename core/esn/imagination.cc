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

namespace {

// The BMUs a closed loop feeds back after its h = 1 block `next`: the nearest neurons, or with
// `support` the support decoder's from the loop's current BMUs (its last, else the last
// observed ones).
// A closed loop's current BMUs: those it fed back last, else the last observed ones.
int CurrentArmBmu(const ImaginedRun& run, int observed) {
  return run.arm_bmu.empty() ? observed : run.arm_bmu.back();
}
int CurrentHandBmu(const ImaginedRun& run, int observed) {
  return run.hand_bmu.empty() ? observed : run.hand_bmu.back();
}

void Decode(const PrimitivePredictor& predictor, const float* next,
            const TransitionSupport* support, const ImaginedRun& run, int observed_arm,
            int observed_hand, int* arm, int* hand) {
  const int now_arm = CurrentArmBmu(run, observed_arm);
  const int now_hand = CurrentHandBmu(run, observed_hand);
  if (support == nullptr) {  // the BMUs fed back last bound the search
    predictor.NearestBmus(next, arm, hand, now_arm, now_hand);
    return;
  }
  predictor.SupportBmus(next, 1, now_arm, now_hand, *support, arm, hand);
}

}  // namespace

Imagination Imagine(const Reservoir& reservoir, const PrimitivePredictor& predictor,
                    const NeuronPhaseTable& phases, const MarkovChain& arm_chain,
                    const MarkovChain& hand_chain, ConstRef<MatrixXf> inputs,
                    const std::vector<int>& arm_bmu, const std::vector<int>& hand_bmu,
                    const std::vector<int>& truth_phase, int prefix,
                    const TransitionSupport* support) {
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
  const std::vector<int> truth(truth_phase.begin() + prefix, truth_phase.end());
  // One closed loop per decoder, from the same prefix.
  auto close_loop = [&](const TransitionSupport* decoder, ImaginedRun& run) {
    ReservoirState state(reservoir);
    for (int t = 0; t < prefix; ++t) state.Step(inputs.col(t));
    VectorXf u = inputs.col(prefix - 1);  // context rows stay at their last observed values
    VectorXf next(predictor.next_rows());
    for (int t = prefix; t < steps; ++t) {
      predictor.NextOutputs(state.column(), reservoir.column_stride(), 1, next.data());
      int a = 0, h = 0;
      Decode(predictor, next.data(), decoder, run, arm_bmu[prefix - 1], hand_bmu[prefix - 1], &a,
             &h);
      run.arm_bmu.push_back(a);
      run.hand_bmu.push_back(h);
      run.phase.push_back(phases.Dominant(a, h));
      u.head(arm.dims()) = arm.codebook.col(a);
      u.segment(arm.dims(), d - arm.dims()) = hand.codebook.col(h);
      state.Step(u);
    }
    Score(run, truth);
  };
  close_loop(nullptr, out.esn);
  if (support != nullptr) close_loop(support, out.esn_support);
  MarkovRollout(arm_chain, hand_chain, phases, arm_bmu[prefix - 1], hand_bmu[prefix - 1],
                steps - prefix, &out.markov);
  Score(out.markov, truth);
  return out;
}

std::vector<Imagination> ImagineMany(const Reservoir& reservoir,
                                     const PrimitivePredictor& predictor,
                                     const NeuronPhaseTable& phases, const MarkovChain& arm_chain,
                                     const MarkovChain& hand_chain,
                                     std::span<const ImaginationTrial> trials, int prefix,
                                     int batch_size, const Parallelism& parallelism,
                                     const TransitionSupport* support) {
  NB_DEMAND(batch_size >= 1);
  const auto steps_of = [&](int i) { return trials[i].inputs.steps(); };
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const int steps = steps_of(static_cast<int>(i));
    NB_THROW_UNLESS(prefix >= 1 && prefix < steps, "imagine: prefix: expected 1.."
                                                       << steps - 1 << " steps, got " << prefix);
    NB_DEMAND(static_cast<int>(trials[i].truth_phase->size()) == steps &&
              trials[i].inputs.rows() == reservoir.input_dims());
  }
  // The closed loops: loop l is trial l / loops with decoder l % loops (0: nearest neurons,
  // 1: the support decoder). Longest first (ties by index): the loops still running are a
  // prefix of a batch.
  const int loops = support != nullptr ? 2 : 1;
  std::vector<int> order(trials.size() * loops);
  for (std::size_t l = 0; l < order.size(); ++l) order[l] = static_cast<int>(l);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return steps_of(a / loops) > steps_of(b / loops); });
  const int batches = static_cast<int>((order.size() + batch_size - 1) / batch_size);
  const SomCodebook& arm = predictor.arm();
  const SomCodebook& hand = predictor.hand();
  const int stride = reservoir.column_stride();
  const int input_row = reservoir.input_row();
  std::vector<Imagination> out(trials.size());
  for (Imagination& im : out) im.prefix = prefix;
#pragma omp parallel for schedule(dynamic, 1) num_threads(parallelism.num_threads())
  for (int b = 0; b < batches; ++b) {
    const int begin = b * batch_size;
    const int size = std::min(batch_size, static_cast<int>(order.size()) - begin);
    const int* members = order.data() + begin;
    MatrixXf z(stride, size);
    VectorXf workspace(reservoir.workspace_floats(size));
    MatrixXf next(predictor.next_rows(), size);
    // The nearest-neuron loops' blocks, gathered to be decoded together, their guesses (the
    // BMUs each fed back last) and neurons.
    MatrixXf gathered(predictor.target_dims(), size);
    std::vector<int> guess_arm(size), guess_hand(size), nearest_arm(size), nearest_hand(size);
    std::vector<int> slot(size);
    reservoir.ResetColumns(z.data(), size);
    int active = size;
    for (int t = 0;; ++t) {
      while (active > 0 && steps_of(members[active - 1] / loops) <= t) --active;
      if (active == 0) break;
      if (t < prefix) {
        for (int j = 0; j < active; ++j) {
          trials[members[j] / loops].inputs.Write(
              t, z.data() + static_cast<long>(j) * stride + input_row);
        }
      } else {
        // The h = 1 prediction of every running loop becomes its next BMU input; the
        // context rows keep their last observed values.
        predictor.NextOutputs(z.data(), stride, active, next.data());
        int gathered_count = 0;
        for (int j = 0; j < active; ++j) {
          if (members[j] % loops == 1) continue;
          const int i = members[j] / loops;
          const ImaginedRun& run = out[i].esn;
          guess_arm[gathered_count] = CurrentArmBmu(run, (*trials[i].arm_bmu)[prefix - 1]);
          guess_hand[gathered_count] = CurrentHandBmu(run, (*trials[i].hand_bmu)[prefix - 1]);
          gathered.col(gathered_count) = next.col(j).head(predictor.target_dims());
          slot[j] = gathered_count++;
        }
        predictor.NearestBmusOfBlocks(gathered.data(), static_cast<int>(gathered.rows()),
                                      gathered_count, guess_arm.data(), guess_hand.data(),
                                      nearest_arm.data(), nearest_hand.data());
        for (int j = 0; j < active; ++j) {
          const int i = members[j] / loops;
          const bool on_support = members[j] % loops == 1;
          const ImaginationTrial& trial = trials[i];
          ImaginedRun& run = on_support ? out[i].esn_support : out[i].esn;
          int a = 0, h = 0;
          if (on_support) {
            Decode(predictor, next.col(j).data(), support, run, (*trial.arm_bmu)[prefix - 1],
                   (*trial.hand_bmu)[prefix - 1], &a, &h);
          } else {
            a = nearest_arm[slot[j]];
            h = nearest_hand[slot[j]];
          }
          run.arm_bmu.push_back(a);
          run.hand_bmu.push_back(h);
          run.phase.push_back(phases.Dominant(a, h));
          float* u = z.data() + static_cast<long>(j) * stride + input_row;
          trial.inputs.Write(prefix - 1, u);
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
    if (support != nullptr) Score(out[i].esn_support, truth);
  }
  return out;
}

}  // namespace nicobench::esn
