// Whole runs of an ESN grid over teams of MPI ranks (core/distributed/communicator.h).
//
// The K ranks form T teams of contiguous ranks (rank 0 leads team 0). Every unit of the grid (a run with one context, in grid order: run
// major) goes to one team, which runs it alone: on a team of one rank as one process does,
// on a larger team split over its members by lockstep groups (distributed_esn.h). A unit's
// result does not depend on the team that runs it nor on the team's size, so rank 0, which
// gathers every unit's result in grid order, writes the esn.json and model files of one
// process for any K and T. The plan (team sizes, units per team, the time model that
// chooses them): esn_team_plan.h.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bench/pipeline/distributed_features.h"
#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/esn_stage.h"
#include "bench/pipeline/esn_team_plan.h"
#include "core/distributed/communicator.h"

namespace nicobench::pipeline {

// A finished unit's result as bytes (every field but the name, context, reservoir and
// lambda, which the grid gives, and the evaluation, which UnpackEsnRun recomputes from the
// predictions; with the prediction readout and its test scores where the unit trained
// one), and back. Unpacking gives the same bits as the packed result.
std::string PackEsnRun(const EsnRunResult& run);
EsnRunResult UnpackEsnRun(const std::string& bytes, const EsnRunSpec& spec, esn::Context context,
                          int classes);

// Every unit's result on rank 0 in grid order: `mine` holds this rank's team's units in grid
// order (on every member of the team; only the team's first rank sends them). Rank 0
// returns all units; another rank returns `mine`. A collective of every rank of `world`.
std::vector<EsnRunResult> GatherEsnRunsToRoot(std::vector<EsnRunResult> mine,
                                              const EsnTeamPlan& plan, const EsnGrid& grid,
                                              int classes, const Communicator& world,
                                              CommunicationVolume* volume);

}  // namespace nicobench::pipeline
