#include "bench/pipeline/esn_team_plan.h"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "core/common/check.h"
#include "core/distributed/communicator.h"
#include "core/esn/state_collection.h"

namespace nicobench::pipeline {
namespace {

constexpr int kGroups = esn::kLockstepGroups;

// Measured constants (EsnPlanMachine::Measured); they set only the plan, never a result.
//
// BM_StateCollectionTraining (bench/micro/esn_benchmark.cc: 512 synthetic trials, 31,700
// steps, D = 31, connectivity 0.1, the default mixed-precision X^T X), 1 thread, commit
// e84e1db, 2026-12-16, this machine (AMD EPYC, 2 cores shared with other builds; CPU time,
// as a rank with a core of its own; medians of 3): N = 300 59.5 ms, N = 1000 473 ms, that is
// 71 and 86 GFLOP/s of EstimateEsnUnitCost's count; their mean.
constexpr double kLockstepFlopsPerSecond = 78e9;
// MPI_Gatherv of 32 MiB from rank 1 to rank 0 under `mpirun -n 2` (OpenMPI 4.1, shared-memory
// loopback), this machine, 2026-12-16: medians of 7, three runs 33.0, 34.9, 32.8 ms.
constexpr double kMergeBytesPerSecond = 1.0e9;
// The same with 8 bytes: median 0.52 us; Communicator::GatherToRoot sends the sizes first,
// so two messages a collective.
constexpr double kMessageSeconds = 1.0e-6;
// Cholesky of X^T X + lambda I and the triangular solves (ridge_readout.cc).
double SolveFlops(double features, double classes) {
  return features * features * features / 3.0 + 2.0 * features * features * classes;
}

int CeilDiv(int a, int b) { return (a + b - 1) / b; }

std::vector<int> EqualSizes(int ranks, int teams) {
  std::vector<int> sizes;
  for (int t = 0; t < teams; ++t) {
    const auto [begin, end] = ContiguousRange(ranks, t, teams);
    sizes.push_back(static_cast<int>(end - begin));
  }
  return sizes;
}

// The longest-first assignment of the units to teams of `sizes`: in decreasing time on one
// rank (ties: grid order), each unit goes to the team whose finish time would be least after
// taking it (ties: lowest team). Fills team_of_unit and predicted_seconds.
void AssignLongestFirst(std::span<const EsnUnitCost> units, const EsnPlanMachine& machine,
                        EsnTeamPlan* plan) {
  const std::size_t n = units.size();
  std::vector<double> alone(n);
  for (std::size_t u = 0; u < n; ++u) alone[u] = PredictedUnitSeconds(units[u], 1, machine);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return alone[static_cast<std::size_t>(a)] > alone[static_cast<std::size_t>(b)];
  });
  std::vector<double> load(plan->team_size.size(), 0.0);
  plan->team_of_unit.assign(n, 0);
  for (int u : order) {
    int best = -1;
    double best_finish = 0.0;
    for (std::size_t t = 0; t < load.size(); ++t) {
      const double finish =
          load[t] + PredictedUnitSeconds(units[static_cast<std::size_t>(u)], plan->team_size[t],
                                         machine);
      if (best < 0 || finish < best_finish) {
        best = static_cast<int>(t);
        best_finish = finish;
      }
    }
    load[static_cast<std::size_t>(best)] = best_finish;
    plan->team_of_unit[static_cast<std::size_t>(u)] = best;
  }
  plan->predicted_seconds = *std::max_element(load.begin(), load.end());
}

EsnTeamPlan PlanOfSizes(std::vector<int> sizes, std::span<const EsnUnitCost> units,
                        const EsnPlanMachine& machine) {
  EsnTeamPlan plan;
  plan.teams = static_cast<int>(sizes.size());
  plan.team_size = std::move(sizes);
  int rank = 0;
  for (int t = 0; t < plan.teams; ++t) {
    plan.first_rank.push_back(rank);
    for (int i = 0; i < plan.team_size[static_cast<std::size_t>(t)]; ++i) {
      plan.team_of_rank.push_back(t);
      ++rank;
    }
  }
  AssignLongestFirst(units, machine, &plan);
  return plan;
}

// The team shapes the automatic plan chooses among, in order: T equal teams (T = 1 ..
// min(ranks, units)); then h big teams of b1 ranks and the other ranks in teams of b2 < b1
// (the left-over ranks join the last team), for b1 and b2 the sizes at which a member's
// share of the 8 groups falls (1, 2, 3, 4, 8 ranks) and every h that fits.
std::vector<std::vector<int>> CandidateShapes(int ranks, int units) {
  std::vector<std::vector<int>> shapes;
  for (int t = 1; t <= std::min(ranks, units); ++t) shapes.push_back(EqualSizes(ranks, t));
  std::vector<int> useful;
  for (int s = 1; s <= kGroups; ++s) {
    if (s == 1 || CeilDiv(kGroups, s) < CeilDiv(kGroups, s - 1)) useful.push_back(s);
  }
  for (int b1 : useful) {
    for (int b2 : useful) {
      if (b2 >= b1 || b1 > ranks) continue;
      for (int h = 1; h * b1 <= ranks; ++h) {
        const int rest = ranks - h * b1;
        const int small = rest / b2;
        if (h + small > units) continue;
        std::vector<int> sizes(static_cast<std::size_t>(h), b1);
        sizes.insert(sizes.end(), static_cast<std::size_t>(small), b2);
        sizes.back() += rest - small * b2;
        shapes.push_back(std::move(sizes));
      }
    }
  }
  return shapes;
}

}  // namespace

EsnPlanMachine EsnPlanMachine::Measured(int threads) {
  EsnPlanMachine m;
  m.threads = std::max(1, threads);
  m.flops_per_second = kLockstepFlopsPerSecond;
  m.bytes_per_second = kMergeBytesPerSecond;
  m.message_seconds = kMessageSeconds;
  return m;
}

EsnUnitCost EstimateEsnUnitCost(const EsnUnitShape& s, const EsnPlanMachine& machine) {
  NB_DEMAND(s.units >= 1 && s.dims >= 0 && s.train_steps >= 0 && s.test_steps >= 0 &&
            s.classes >= 1 && machine.flops_per_second > 0);
  const double n = s.units;
  const double features = n + (s.bias ? 1.0 : 0.0);
  const double classes = s.classes;
  // A reservoir step: W_res z (CSR), W_in u (dense), the leak (a few per unit).
  const double step = 2.0 * s.connectivity * n * n + 2.0 * n * s.dims + 4.0 * n;
  // A training step adds the lower X^T X (F (F + 1) / 2 multiply-adds) and X^T Y; a test
  // step the readout.
  const double train = step + features * (features + 1.0) + 2.0 * features * classes;
  const double test = step + 2.0 * features * classes;
  EsnUnitCost cost;
  cost.seconds = (static_cast<double>(s.train_steps) * train +
                  static_cast<double>(s.test_steps) * test) /
                 machine.flops_per_second;
  cost.serial_seconds = SolveFlops(features, classes) / machine.flops_per_second;
  cost.group_bytes = 8.0 * (features * (features + 1.0) / 2.0 + features * classes);
  cost.result_bytes = 8.0 * features * classes + 4.0 * static_cast<double>(s.test_steps);
  return cost;
}

double PredictedUnitSeconds(const EsnUnitCost& cost, int team_size,
                            const EsnPlanMachine& machine) {
  NB_DEMAND(team_size >= 1);
  const int groups = CeilDiv(kGroups, team_size);  // on the busiest member
  const int passes = CeilDiv(groups, std::max(1, machine.threads));
  double seconds = cost.seconds / kGroups * passes + cost.serial_seconds;
  if (team_size > 1) {
    const double others = team_size - 1;
    const double bytes = (kGroups - groups) * cost.group_bytes + others * cost.result_bytes;
    // A gather of the groups, a broadcast of W_out, an all-gather of the predictions.
    seconds += bytes / machine.bytes_per_second + 3.0 * others * machine.message_seconds;
  }
  return seconds;
}

EsnTeamPlan PlanEsnTeams(std::span<const EsnUnitCost> units, int ranks, int requested_teams,
                         const EsnPlanMachine& machine) {
  NB_DEMAND(ranks >= 1 && !units.empty() && machine.bytes_per_second > 0);
  NB_THROW_UNLESS(requested_teams >= 0 && requested_teams <= ranks,
                  "--teams: expected 0.." << ranks
                                          << " (the ranks; 0: planned from the runs' costs), got "
                                          << requested_teams);
  const int count = static_cast<int>(units.size());
  if (requested_teams > 0) {
    return PlanOfSizes(EqualSizes(ranks, std::min(requested_teams, count)), units, machine);
  }
  EsnTeamPlan best;
  bool have = false;
  for (std::vector<int>& sizes : CandidateShapes(ranks, count)) {
    EsnTeamPlan plan = PlanOfSizes(std::move(sizes), units, machine);
    if (!have || plan.predicted_seconds < best.predicted_seconds ||
        (plan.predicted_seconds == best.predicted_seconds && plan.teams < best.teams)) {
      best = std::move(plan);
      have = true;
    }
  }
  best.automatic = true;
  return best;
}

std::string DescribeEsnTeamPlan(const EsnTeamPlan& plan) {
  std::ostringstream out;
  out << plan.teams << (plan.teams == 1 ? " team" : " teams") << " of ranks (sizes ";
  for (std::size_t t = 0; t < plan.team_size.size();) {
    std::size_t end = t;
    while (end < plan.team_size.size() && plan.team_size[end] == plan.team_size[t]) ++end;
    out << (t == 0 ? "" : ", ") << plan.team_size[t];
    if (end - t > 1) out << " x " << end - t;
    t = end;
  }
  out << "), " << (plan.automatic ? "planned" : "as asked") << ", predicted "
      << plan.predicted_seconds << " s";
  return out.str();
}

}  // namespace nicobench::pipeline
