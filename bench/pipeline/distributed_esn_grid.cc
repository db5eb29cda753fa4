#include "bench/pipeline/distributed_esn_grid.h"

#include <array>
#include <cstdint>
#include <memory>
#include <utility>

#include "bench/pipeline/distributed_esn.h"
#include "bench/pipeline/stopwatch.h"
#include "core/common/check.h"
#include "core/distributed/byte_buffer.h"
#include "core/esn/state_collection.h"

namespace nicobench::pipeline {
namespace {

// The doubles of a horizon's metrics, in declaration order.
template <typename Metrics>
auto MetricFields(Metrics& m) {
  return std::array{&m.arm_top1,
                    &m.hand_top1,
                    &m.both_top1,
                    &m.arm_grid_distance,
                    &m.hand_grid_distance,
                    &m.rmse,
                    &m.phase_accuracy,
                    &m.arm_change_fraction,
                    &m.hand_change_fraction,
                    &m.arm_change_top1,
                    &m.hand_change_top1,
                    &m.arm_predicted_stay,
                    &m.hand_predicted_stay,
                    &m.snap_rmse};
}

void PutMetrics(ByteWriter& out, const std::vector<esn::HorizonMetrics>& metrics) {
  out.Put(static_cast<std::uint64_t>(metrics.size()));
  for (const esn::HorizonMetrics& m : metrics) {
    out.Put(m.horizon);
    out.Put(m.samples);
    for (const double* field : MetricFields(m)) out.Put(*field);
  }
}

std::vector<esn::HorizonMetrics> GetMetrics(ByteReader& in) {
  std::vector<esn::HorizonMetrics> metrics(static_cast<std::size_t>(in.Get<std::uint64_t>()));
  for (esn::HorizonMetrics& m : metrics) {
    m.horizon = in.Get<int>();
    m.samples = in.Get<std::int64_t>();
    for (double* field : MetricFields(m)) *field = in.Get<double>();
  }
  return metrics;
}

// The prediction readout and its test scores, after a flag (0: none).
void PutPrediction(ByteWriter& out, const EsnPredictionResult* p) {
  out.Put(static_cast<std::uint8_t>(p != nullptr));
  if (p == nullptr) return;
  out.Put(p->readout.units());
  out.Put(p->readout.inputs());
  out.Put(static_cast<std::uint8_t>(p->readout.bias()));
  PutMatrix(out, p->readout.w_out());
  out.Put(p->horizon);
  out.Put(static_cast<std::uint8_t>(p->readout_input));
  out.Put(p->lambda);
  out.Put(p->train_samples);
  out.Put(p->seconds_solve);
  for (const auto* metrics : {&p->evaluation.model, &p->evaluation.persistence,
                              &p->evaluation.markov, &p->evaluation.support}) {
    PutMetrics(out, *metrics);
  }
  out.Put(p->seconds_score);
}

std::shared_ptr<const EsnPredictionResult> GetPrediction(ByteReader& in) {
  if (in.Get<std::uint8_t>() == 0) return nullptr;
  const int units = in.Get<int>();
  const int inputs = in.Get<int>();
  const bool bias = in.Get<std::uint8_t>() != 0;
  MatrixXd w_out = GetMatrix<MatrixXd>(in);
  auto p = std::make_shared<EsnPredictionResult>(EsnPredictionResult{
      esn::RidgeReadout(units, inputs, bias, std::move(w_out)), 0, false, 0.0, 0, 0.0, {}});
  p->horizon = in.Get<int>();
  p->readout_input = in.Get<std::uint8_t>() != 0;
  p->lambda = in.Get<double>();
  p->train_samples = in.Get<std::int64_t>();
  p->seconds_solve = in.Get<double>();
  for (auto* metrics : {&p->evaluation.model, &p->evaluation.persistence, &p->evaluation.markov,
                        &p->evaluation.support}) {
    *metrics = GetMetrics(in);
  }
  p->seconds_score = in.Get<double>();
  return p;
}

}  // namespace

std::string PackEsnRun(const EsnRunResult& run) {
  ByteWriter out;
  out.Put(run.dims);
  out.Put(run.train_steps);
  out.Put(run.test_steps);
  for (double s : {run.seconds_reservoir, run.seconds_train, run.seconds_solve, run.seconds_test,
                   run.seconds}) {
    out.Put(s);
  }
  PutMatrix(out, run.w_res);
  PutMatrix(out, run.w_in);
  PutMatrix(out, run.w_out);
  out.Put(static_cast<std::uint64_t>(run.test_predictions.size()));
  for (const esn::TrialPredictions& tp : run.test_predictions) {
    out.Put(tp.trial_id);
    out.PutVector(tp.frame);
    out.PutVector(tp.truth);
    out.PutVector(tp.predicted);
  }
  PutPrediction(out, run.prediction.get());
  return std::move(out.data());
}

EsnRunResult UnpackEsnRun(const std::string& bytes, const EsnRunSpec& spec, esn::Context context,
                          int classes) {
  ByteReader in(bytes);
  EsnRunResult run;
  run.run = spec.name;
  run.context = context;
  run.reservoir = spec.reservoir;
  run.lambda = spec.lambda;
  run.dims = in.Get<int>();
  run.train_steps = in.Get<std::int64_t>();
  run.test_steps = in.Get<std::int64_t>();
  for (double* s : {&run.seconds_reservoir, &run.seconds_train, &run.seconds_solve,
                    &run.seconds_test, &run.seconds}) {
    *s = in.Get<double>();
  }
  run.w_res = GetMatrix<MatrixXf>(in);
  run.w_in = GetMatrix<MatrixXf>(in);
  run.w_out = GetMatrix<MatrixXd>(in);
  run.test_predictions.resize(static_cast<std::size_t>(in.Get<std::uint64_t>()));
  for (esn::TrialPredictions& tp : run.test_predictions) {
    tp.trial_id = in.Get<int>();
    tp.frame = in.GetVector<int>();
    tp.truth = in.GetVector<int>();
    tp.predicted = in.GetVector<int>();
  }
  run.prediction = GetPrediction(in);
  NB_DEMAND(in.done());
  // What the rank that ran it computed from the same predictions (EvaluatePhases is a
  // deterministic function of them).
  run.evaluation = esn::EvaluatePhases(run.test_predictions, classes);
  NB_DEMAND(run.evaluation.scored_steps == run.test_steps);
  return run;
}

std::vector<EsnRunResult> GatherEsnRunsToRoot(std::vector<EsnRunResult> mine,
                                              const EsnTeamPlan& plan, const EsnGrid& grid,
                                              int classes, const Communicator& world,
                                              CommunicationVolume* volume) {
  NB_DEMAND(static_cast<int>(plan.team_of_rank.size()) == world.size());
  const int team = plan.team_of_rank[static_cast<std::size_t>(world.rank())];
  const bool leads = plan.first_rank[static_cast<std::size_t>(team)] == world.rank();
  // Rank 0 keeps its own team's results; the other teams' first ranks send theirs.
  ByteWriter local;
  if (leads && !world.is_root()) {
    for (const EsnRunResult& run : mine) {
      const std::string packed = PackEsnRun(run);  // its length, then its bytes
      local.Put(static_cast<std::uint64_t>(packed.size()));
      local.Put(packed.data(), packed.size());
    }
  }
  const auto start = StageClock::now();
  const std::vector<std::string> parts = world.GatherToRoot(local.data());
  if (volume != nullptr) {
    std::size_t bytes = 0;
    for (const std::string& part : parts) bytes += part.size();
    volume->bytes += static_cast<std::int64_t>(world.is_root() ? bytes : local.data().size());
    volume->seconds += SecondsSince(start);
  }
  if (!world.is_root()) return mine;
  std::vector<ByteReader> readers;
  readers.reserve(parts.size());
  for (const std::string& part : parts) readers.emplace_back(part);
  std::vector<EsnRunResult> all;
  std::size_t own = 0;
  std::size_t unit = 0;
  for (const EsnRunSpec& spec : grid.runs) {
    for (esn::Context context : grid.contexts) {
      const int t = plan.team_of_unit[unit++];
      if (t == 0) {
        NB_DEMAND(own < mine.size());
        all.push_back(std::move(mine[own++]));
        continue;
      }
      const std::vector<char> bytes =
          readers[static_cast<std::size_t>(plan.first_rank[static_cast<std::size_t>(t)])]
              .GetVector<char>();
      all.push_back(UnpackEsnRun(std::string(bytes.begin(), bytes.end()), spec, context, classes));
    }
  }
  NB_DEMAND(own == mine.size() && unit == plan.team_of_unit.size());
  for (const ByteReader& in : readers) NB_DEMAND(in.done());
  return all;
}

}  // namespace nicobench::pipeline
