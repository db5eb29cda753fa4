// The plan of an ESN grid over MPI ranks: how many teams of ranks, of which sizes, and
// which units (a run with one context) each team runs (distributed_esn_grid.h runs it).
//
// Teams are contiguous ranks in team order (rank 0 leads team 0). A unit runs on one team:
// on one rank as one process does, on s > 1 ranks split by the 8 lockstep groups (member m
// of the team takes groups m, m + s, ...), the groups' X^T X and X^T Y merged on the team's
// first rank. Whatever the plan, a unit's result is the one of one process, so the plan
// changes only the time.
//
// The time model (PredictedUnitSeconds), deterministic and from the units' shapes alone:
//   compute  the lockstep passes of all 8 groups on one thread (EstimateEsnUnitCost: FLOP
//            of the reservoir steps and the X^T X updates at a measured rate), divided by
//            the groups the busiest member runs at once: (seconds / 8) ceil(ceil(8 / s) / T)
//            for s ranks of T threads (groups are whole: a thread takes whole groups);
//   serial   the ridge solve on the team's first rank (not divided);
//   merge    on s > 1 ranks, the first rank receives the other members' groups, (8 -
//            ceil(8 / s)) lower X^T X and X^T Y, and every member receives W_out and the test
//            predictions: bytes at a measured rate plus a latency per message.
// A plan's predicted makespan is its busiest team's sum of unit times. The automatic plan
// (requested_teams 0) is the least makespan over a fixed family of team shapes (equal teams,
// and a few big teams beside small ones), each filled by the longest-first rule; ties go to
// the fewer teams, then to the earlier shape.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace nicobench::pipeline {

// The shape of one unit, from which its cost follows.
struct EsnUnitShape {
  int units = 0;                 // N
  int dims = 0;                  // D, the input rows
  double connectivity = 0.1;     // of W_res (sparse: CSR, 2 connectivity N^2 FLOP a step)
  std::int64_t train_steps = 0;  // the training pass's collected steps
  std::int64_t test_steps = 0;
  int classes = 0;
  bool bias = true;
};

struct EsnUnitCost {
  double seconds = 0.0;         // the lockstep passes of all 8 groups on one thread
  double serial_seconds = 0.0;  // the ridge solve on the team's first rank
  double group_bytes = 0.0;     // one group's lower X^T X and X^T Y
  double result_bytes = 0.0;    // W_out and the test predictions, sent to every member
};

// The constants of the time model, with their sources.
struct EsnPlanMachine {
  int threads = 1;  // per rank
  // One thread's FLOP rate on the lockstep training pass, the bytes per second and the
  // seconds per message of a gather to one rank. Measured() gives the figures measured on
  // this machine (bench/micro esn_benchmark, a loopback MPI gather; their sources are beside
  // the constants in esn_team_plan.cc).
  double flops_per_second = 0.0;
  double bytes_per_second = 0.0;
  double message_seconds = 0.0;
  // The measured constants (above) with `threads` threads per rank.
  static EsnPlanMachine Measured(int threads);
};

// @pre shape.units >= 1, dims >= 0, steps >= 0, classes >= 1.
EsnUnitCost EstimateEsnUnitCost(const EsnUnitShape& shape, const EsnPlanMachine& machine);

// The predicted seconds of a unit on a team of `team_size` ranks. @pre team_size >= 1.
double PredictedUnitSeconds(const EsnUnitCost& cost, int team_size, const EsnPlanMachine& machine);

struct EsnTeamPlan {
  int teams = 1;
  std::vector<int> team_size;     // [teams]
  std::vector<int> team_of_rank;  // [ranks]
  std::vector<int> first_rank;    // [teams]: the rank leading each team
  std::vector<int> team_of_unit;  // [units], grid order
  double predicted_seconds = 0.0;  // the busiest team's predicted time
  bool automatic = false;          // chosen by the model (requested_teams 0)
};

// @param requested_teams  0: the automatic plan; otherwise min(requested, units) equal teams.
// @throws InputError naming --teams if requested_teams is outside 0..ranks.
// @pre ranks >= 1 and at least one unit.
EsnTeamPlan PlanEsnTeams(std::span<const EsnUnitCost> units, int ranks, int requested_teams,
                         const EsnPlanMachine& machine);

// "3 teams of ranks (sizes 2, 1, 1), predicted 12.3 s".
std::string DescribeEsnTeamPlan(const EsnTeamPlan& plan);

}  // namespace nicobench::pipeline
