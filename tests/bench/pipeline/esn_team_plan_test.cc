#include "bench/pipeline/esn_team_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

#include "core/common/check.h"

namespace nicobench::pipeline {
namespace {

// Round constants, so that the expectations below follow by hand.
EsnPlanMachine TestMachine(int threads = 1) {
  EsnPlanMachine m;
  m.threads = threads;
  m.flops_per_second = 1e9;
  m.bytes_per_second = 1e9;
  m.message_seconds = 1e-5;
  return m;
}

// A unit of the default grid's shape: 3,360 training trials of about 75 steps at the ESN
// stride, 840 test trials.
EsnUnitCost Unit(int units, int dims, const EsnPlanMachine& machine) {
  EsnUnitShape s;
  s.units = units;
  s.dims = dims;
  s.train_steps = 250'000;
  s.test_steps = 62'000;
  s.classes = 7;
  return EstimateEsnUnitCost(s, machine);
}

// The default grid's 36 units (N of R1..R9, D of the four contexts with 7 + 6 features).
std::vector<EsnUnitCost> PaperGrid(const EsnPlanMachine& machine) {
  std::vector<EsnUnitCost> units;
  for (int n : {30, 100, 300, 300, 300, 300, 300, 500, 1000}) {
    for (int d : {13, 20, 14, 21}) units.push_back(Unit(n, d, machine));
  }
  return units;
}

// Every rank on one team, the teams contiguous from rank 0, every unit on a team.
void ExpectWellFormed(const EsnTeamPlan& plan, int ranks, std::size_t units) {
  ASSERT_EQ(static_cast<int>(plan.team_size.size()), plan.teams);
  ASSERT_EQ(static_cast<int>(plan.team_of_rank.size()), ranks);
  EXPECT_EQ(std::accumulate(plan.team_size.begin(), plan.team_size.end(), 0), ranks);
  int rank = 0;
  for (int t = 0; t < plan.teams; ++t) {
    EXPECT_GE(plan.team_size[t], 1);
    EXPECT_EQ(plan.first_rank[t], rank);
    for (int i = 0; i < plan.team_size[t]; ++i) EXPECT_EQ(plan.team_of_rank[rank++], t);
  }
  ASSERT_EQ(plan.team_of_unit.size(), units);
  for (int t : plan.team_of_unit) {
    EXPECT_GE(t, 0);
    EXPECT_LT(t, plan.teams);
  }
}

// The busiest team's predicted time, recomputed from the plan.
double Makespan(const EsnTeamPlan& plan, const std::vector<EsnUnitCost>& units,
                const EsnPlanMachine& machine) {
  std::vector<double> load(plan.teams, 0.0);
  for (std::size_t u = 0; u < units.size(); ++u) {
    const int t = plan.team_of_unit[u];
    load[t] += PredictedUnitSeconds(units[u], plan.team_size[t], machine);
  }
  return *std::max_element(load.begin(), load.end());
}

TEST(EsnTeamPlanTest, CostIsTheCountedFlopsAndBytes) {
  EsnUnitShape s;
  s.units = 10;
  s.dims = 2;
  s.connectivity = 0.5;
  s.train_steps = 100;
  s.test_steps = 50;
  s.classes = 3;
  EsnPlanMachine m = TestMachine();
  m.flops_per_second = 1e3;
  const EsnUnitCost c = EstimateEsnUnitCost(s, m);
  // A step: 2 c N^2 + 2 N D + 4 N = 180; training adds F (F + 1) + 2 F C = 132 + 66 (F = 11),
  // a test step 2 F C = 66: 100 x 378 + 50 x 246 = 50,100 FLOP.
  EXPECT_DOUBLE_EQ(c.seconds, 50.1);
  EXPECT_DOUBLE_EQ(c.serial_seconds, (11.0 * 11 * 11 / 3 + 2.0 * 11 * 11 * 3) / 1e3);
  EXPECT_DOUBLE_EQ(c.group_bytes, 8.0 * (66 + 33));
  EXPECT_DOUBLE_EQ(c.result_bytes, 8.0 * 33 + 4.0 * 50);
}

TEST(EsnTeamPlanTest, UnitTimeFollowsTheGroupsOfTheBusiestMember) {
  EsnUnitCost c;
  c.seconds = 8.0;
  c.serial_seconds = 0.5;
  c.group_bytes = 1e9;  // 1 s a group at 1 GB/s
  const EsnPlanMachine m = TestMachine();
  EXPECT_DOUBLE_EQ(PredictedUnitSeconds(c, 1, m), 8.5);
  // 2 ranks: 4 groups each, the other 4 sent: 4 + 0.5 + 4 s + 3 messages.
  EXPECT_DOUBLE_EQ(PredictedUnitSeconds(c, 2, m), 4.0 + 0.5 + 4.0 + 3e-5);
  // 5..7 ranks: still 2 groups on the busiest member, and more groups sent than on 4.
  for (int s : {5, 6, 7}) EXPECT_GT(PredictedUnitSeconds(c, s, m), PredictedUnitSeconds(c, 4, m));
  // Two threads on one rank run two groups at once.
  EXPECT_DOUBLE_EQ(PredictedUnitSeconds(c, 1, TestMachine(2)), 4.5);
  // Without merge costs 8 ranks are 8 times as fast in compute.
  c.group_bytes = 0.0;
  EXPECT_NEAR(PredictedUnitSeconds(c, 8, m), 1.0 + 0.5, 1e-3);
}

TEST(EsnTeamPlanTest, EqualUnitsGetOneTeamPerRank) {
  const EsnPlanMachine m = TestMachine();
  const std::vector<EsnUnitCost> units(12, Unit(300, 20, m));
  const EsnTeamPlan plan = PlanEsnTeams(units, 3, 0, m);
  ExpectWellFormed(plan, 3, units.size());
  EXPECT_TRUE(plan.automatic);
  EXPECT_EQ(plan.team_size, (std::vector<int>{1, 1, 1}));
  for (int t = 0; t < 3; ++t) EXPECT_EQ(std::count(plan.team_of_unit.begin(), plan.team_of_unit.end(), t), 4);
  EXPECT_NEAR(plan.predicted_seconds, 4 * PredictedUnitSeconds(units[0], 1, m), 1e-9);
}

TEST(EsnTeamPlanTest, OneHugeUnitGetsABigTeam) {
  const EsnPlanMachine m = TestMachine();
  std::vector<EsnUnitCost> units(40, Unit(30, 13, m));
  units.insert(units.begin() + 17, Unit(1000, 21, m));  // grid order does not matter
  const int ranks = 9;
  const EsnTeamPlan plan = PlanEsnTeams(units, ranks, 0, m);
  ExpectWellFormed(plan, ranks, units.size());
  const int huge_team = plan.team_of_unit[17];
  EXPECT_GE(plan.team_size[huge_team], 4) << DescribeEsnTeamPlan(plan);
  EXPECT_GT(plan.teams, 1) << DescribeEsnTeamPlan(plan);  // the small units elsewhere too
  // The huge unit is more than its team's share of the time: no other team is busier than it.
  EXPECT_NEAR(Makespan(plan, units, m), plan.predicted_seconds, 1e-9 * plan.predicted_seconds);
  // Better than one team per rank (the huge unit alone on one rank) by more than 2x, and no
  // worse than any count of equal teams.
  const EsnTeamPlan per_rank = PlanEsnTeams(units, ranks, ranks, m);
  EXPECT_LT(2 * plan.predicted_seconds, per_rank.predicted_seconds);
  for (int t = 1; t <= ranks; ++t) {
    EXPECT_LE(plan.predicted_seconds, PlanEsnTeams(units, ranks, t, m).predicted_seconds) << t;
  }
}

TEST(EsnTeamPlanTest, MoreRanksThanUnitsGiveEachUnitATeam) {
  const EsnPlanMachine m = TestMachine();
  const std::vector<EsnUnitCost> units(3, Unit(1000, 21, m));
  const EsnTeamPlan plan = PlanEsnTeams(units, 10, 0, m);
  ExpectWellFormed(plan, 10, units.size());
  EXPECT_EQ(plan.teams, 3);
  EXPECT_EQ(std::set<int>(plan.team_of_unit.begin(), plan.team_of_unit.end()).size(), 3u);
  for (int s : plan.team_size) EXPECT_GE(s, 3);
  // A unit over 3 ranks (3 groups on the busiest) or 4 (2): at most 3/8 of its time alone.
  EXPECT_LT(plan.predicted_seconds, 0.4 * PredictedUnitSeconds(units[0], 1, m));
}

TEST(EsnTeamPlanTest, ThePaperGridIsPlannedFromItsCostsAlone) {
  const EsnPlanMachine m = TestMachine();
  const std::vector<EsnUnitCost> units = PaperGrid(m);
  double total = 0.0;
  for (const EsnUnitCost& u : units) total += PredictedUnitSeconds(u, 1, m);
  for (int ranks : {1, 2, 3, 8, 32, 128}) {
    const EsnTeamPlan plan = PlanEsnTeams(units, ranks, 0, m);
    ExpectWellFormed(plan, ranks, units.size());
    EXPECT_NEAR(Makespan(plan, units, m), plan.predicted_seconds, 1e-9 * plan.predicted_seconds);
    // Deterministic: the same costs and ranks give the same plan.
    const EsnTeamPlan again = PlanEsnTeams(units, ranks, 0, m);
    EXPECT_EQ(again.team_size, plan.team_size);
    EXPECT_EQ(again.team_of_unit, plan.team_of_unit);
    // Never worse than the equal teams the family contains, one team per rank among them.
    for (int t = 1; t <= std::min(ranks, 36); ++t) {
      EXPECT_LE(plan.predicted_seconds, PlanEsnTeams(units, ranks, t, m).predicted_seconds);
    }
    // No faster than perfect division, nor than the largest unit on 8 ranks.
    EXPECT_GE(plan.predicted_seconds, total / std::max(ranks, 1) / 1.0001);
  }
  // From 32 ranks on, the four N = 1000 units (14 % of the work each) are split, where one
  // team per rank would leave each on one rank.
  const EsnTeamPlan wide = PlanEsnTeams(units, 32, 0, m);
  for (int u = 32; u < 36; ++u) EXPECT_GE(wide.team_size[wide.team_of_unit[u]], 2) << u;
  EXPECT_LT(1.5 * wide.predicted_seconds, PlanEsnTeams(units, 32, 32, m).predicted_seconds);
}

TEST(EsnTeamPlanTest, AFasterTeamTakesMoreUnits) {
  // Three ranks in two teams: one rank, and two ranks that split each run (twice as fast
  // without merge costs).
  EsnUnitCost c;
  c.seconds = 1.0;
  const EsnTeamPlan plan = PlanEsnTeams(std::vector<EsnUnitCost>(9, c), 3, 2, TestMachine());
  EXPECT_FALSE(plan.automatic);
  EXPECT_EQ(plan.team_of_rank, (std::vector<int>{0, 1, 1}));
  EXPECT_EQ(std::count(plan.team_of_unit.begin(), plan.team_of_unit.end(), 0), 3);
  EXPECT_EQ(std::count(plan.team_of_unit.begin(), plan.team_of_unit.end(), 1), 6);
  // One team: every unit split over every rank.
  const EsnTeamPlan one = PlanEsnTeams(std::vector<EsnUnitCost>(5, c), 4, 1, TestMachine());
  EXPECT_EQ(one.team_size, std::vector<int>{4});
  EXPECT_EQ(one.team_of_unit, std::vector<int>(5, 0));
}

TEST(EsnTeamPlanTest, DescribesThePlan) {
  EsnUnitCost c;
  c.seconds = 1.0;
  const EsnTeamPlan plan = PlanEsnTeams(std::vector<EsnUnitCost>(2, c), 3, 2, TestMachine());
  EXPECT_EQ(DescribeEsnTeamPlan(plan).substr(0, 45), "2 teams of ranks (sizes 1, 2), as asked, pred");
  const EsnTeamPlan four = PlanEsnTeams(std::vector<EsnUnitCost>(4, c), 4, 4, TestMachine());
  EXPECT_EQ(DescribeEsnTeamPlan(four).substr(0, 29), "4 teams of ranks (sizes 1 x 4");
}

TEST(EsnTeamPlanTest, RejectsTeamsOutsideTheRanks) {
  const std::vector<EsnUnitCost> units(4, EsnUnitCost{1.0, 0.0, 0.0, 0.0});
  EXPECT_THROW(PlanEsnTeams(units, 2, 3, TestMachine()), InputError);
  EXPECT_THROW(PlanEsnTeams(units, 2, -1, TestMachine()), InputError);
  try {
    PlanEsnTeams(units, 2, 5, TestMachine());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--teams: expected 0..2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nicobench::pipeline
