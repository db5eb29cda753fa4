// `nicobench bench`: each pipeline stage timed at several thread counts on the same data
// in one run (issue 8). Shared inputs (feature selection, windows, SOM codebooks, ridge
// statistics) are prepared once, untimed, with all threads; then for every stage and every
// thread count one untimed warm-up and R timed repetitions; the value is the median rate.
//
// Stages and units (value = work / seconds of the timed call):
//   generate     frames/s      frames / wall seconds of sim::GenerateDataset of 56 trials
//                              (run seed, trials 0..55) into a scratch file, with
//                              workers = threads (worker processes, see generator.h).
//   correlation  GB/s          57 Stage-1 candidate float rows read: 57 * frames * 4 bytes
//                              / seconds of features::PearsonCorrelation over all frames.
//   som          samples/s     windows * epochs / seconds of som::TrainSom (batch A-SOM,
//                              35x35, 2 epochs, no per-epoch history) on the z-scored arm
//                              windows of pipeline::PrepareSomInputs.
//   som_bmu      samples/s     windows / seconds of som::FindBmus (BMU and second BMU) of
//                              the arm windows on the A-SOM trained once in the setup.
//   esn          steps/s       post-warm-up training steps / training-pass seconds (states
//                              + X^T X) of pipeline::RunEsnStage with one run: R5 (N = 300,
//                              rho 0.99, leak 0.5, lambda 1e-4), ctx-no.
//   ridge        GFLOP/s       (N^3 / 3 + 2 N^2 C) / 1e9 / seconds of esn::SolveRidge with
//                              N = 1000 reservoir units + 1 bias row (the Cholesky
//                              factorisation, N^3/3, plus forward and back substitution for
//                              C = 27 phase columns, 2 N^2 C). The statistics come from an
//                              N = 1000 reservoir (rho 0.9, leak 0.1) driven by the raw arm
//                              features of the first <= 64 trials, collected once.
//   snapshots    frames/s      30 frames / seconds of render::TrialSnapshots::RenderFrame at
//                              640x480. llvmpipe's thread count (LP_NUM_THREADS) is process-
//                              wide, so this stage is measured at 1 list entry only (the
//                              first thread count) and has no scaling; skipped without EGL.
// The ridge solve runs in Eigen with EIGEN_DONT_PARALLELIZE, so it is expected not to scale.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "datasets/dataset_io.h"

namespace nicobench::pipeline {

// Every stage `bench` knows, in run order.
const std::vector<std::string>& BenchStageNames();

// Comma-separated stage list -> stage names (duplicates removed, run order kept).
// @throws InputError naming `option` and the known stages for an unknown or empty list.
std::vector<std::string> ParseBenchStages(const std::string& list, const std::string& option);

// Comma-separated positive thread counts ("1,2"), duplicates removed, order kept.
// @throws InputError naming `option` on anything else.
std::vector<int> ParseThreadsList(const std::string& list, const std::string& option);

struct StageBenchOptions {
  std::vector<std::string> stages = BenchStageNames();
  std::vector<int> threads_list = {1, 2};
  int repetitions = 3;  // timed repetitions per (stage, threads), >= 1
  std::uint64_t seed = 0;
  int som_epochs = 2;
  bool show_progress = true;  // one line per measurement on stderr
};

struct StageMeasurement {
  std::string stage;
  std::string unit;
  int threads = 1;
  double value = 0.0;           // median of `values`
  std::vector<double> values;   // one rate per timed repetition
  std::vector<double> seconds;  // one duration per timed repetition
};

struct StageBenchResult {
  std::vector<StageMeasurement> throughput;    // stage order, then thread-list order
  std::map<std::string, double> scaling;       // stage -> value(2 threads) / value(1 thread)
  std::map<std::string, std::string> skipped;  // stage -> why it did not run
  double setup_seconds = 0.0;
};

// Median of a non-empty list (mean of the two middle values for an even count).
double Median(std::vector<double> values);

// Floating-point operations of a ridge solve with n unknowns and c right-hand sides:
// n^3 / 3 (Cholesky) + 2 n^2 c (two triangular solves per column).
double RidgeSolveFlops(double n, double c);

// Runs the stages of `options` on `dataset`.
// @throws InputError for bad options or a dataset the stages cannot use.
StageBenchResult RunStageBench(const Dataset& dataset, const StageBenchOptions& options);

// results.json's `throughput` array ({stage, threads, unit, value, repetitions}).
nlohmann::json ThroughputToJson(const StageBenchResult& result);
// results.json's `scaling` object ({stage: speed-up}).
nlohmann::json ScalingToJson(const StageBenchResult& result);

// The table printed by `nicobench bench`: stage, unit, one column per thread count,
// speed-up.
std::string StageBenchTable(const StageBenchResult& result, const std::vector<int>& threads_list);

}  // namespace nicobench::pipeline
