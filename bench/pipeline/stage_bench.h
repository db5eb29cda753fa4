// `nicobench bench` and reproduce's throughput stage: the pipeline's own stage objects timed
// on a fixed slice of the run (its first trials, bench_slice.h) with the run's trained maps
// and configuration, at each thread count of a list, by Google
// Benchmark (manual time of the part that counts, one iteration per repetition, R
// repetitions after one untimed warm-up; the value is the median aggregate of the
// per-repetition rates, read back from Google Benchmark's JSON reporter).
//
// Measurements and units (value = work / seconds of the timed part):
//   generate     frames/s   frames / wall seconds of sim::GenerateDataset of generate_trials
//                           (56; run seed, trials 0..55) into a scratch file, workers = threads
//                           (worker processes, see generator.h); the run's own dataset is far too
//                           large to simulate again per repetition.
//   correlation  GB/s       FeatureStage's analysis (AnalyseFeatures at the feature stage's
//                           tau) of the slice's frames; timed: the correlation, which reads
//                           the 57 Stage-1 candidate float rows, 57 * frames * 4 bytes.
//   som          samples/s  windows * epochs / training seconds of TrainSomMap of the A-SOM
//                           with the SOM stage's configuration (size, epochs, algorithm,
//                           seed) on the slice's z-scored arm windows (the run's windows of
//                           the slice's trials).
//   som_bmu      samples/s  windows / seconds of som::FindBmus (BMU and second BMU) of those
//                           windows on the SOM stage's trained A-SOM.
//   esn          steps/s    post-warm-up training steps / seconds of EsnStage's training pass
//                           (CollectRidgeStatistics: states + X^T X) on the slice's EsnInputs,
//                           the run's grid reduced to its single-trial run and ctx-no; the
//                           split, BMU encoding and reservoir are made once in the setup.
//   ridge        GFLOP/s    RidgeSolveFlops(N + 1, 27) / 1e9 / seconds of esn::SolveRidge at
//                           the lambda of the grid's largest run (N units), on statistics of
//                           that run's reservoir driven by the raw arm features of the first
//                           <= 64 trials of the slice, collected once in the setup.
//   snapshots    frames/s   30 frames / seconds of render::TrialSnapshots::RenderFrame of the
//                           slice's first frames at the run's snapshot size and camera. llvmpipe's
//                           thread count is process-wide, so measured at 1 thread only and not
//                           scaled; skipped without EGL.
// The ridge solve runs in Eigen with EIGEN_DONT_PARALLELIZE, so it is expected not to scale.
//
// Against the machine's peaks (machine_peaks.h, same thread count): correlation against the
// triad's GB/s; som and som_bmu against SGEMM, counting 2 K d FLOP per window (the distance
// product); esn against SGEMM (against DGEMM with the all-double X^T X), counting per
// training step 2 nnz(W_res) + 2 N D plus (N + 1)^2 (the step's share of X^T X, float
// products summed in double per block); ridge against DGEMM. generate and snapshots have
// no bounding peak.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bench/pipeline/bench_slice.h"
#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/esn_stage.h"
#include "bench/pipeline/feature_stage.h"
#include "bench/pipeline/machine_peaks.h"
#include "bench/pipeline/som_stage.h"
#include "bench/report/results_schema.h"
#include "datasets/dataset_io.h"

namespace nicobench::pipeline {

// Every stage `bench` knows, in run order.
const std::vector<std::string>& BenchStageNames();

// `stages` in run order, duplicates removed. @throws InputError naming an unknown stage.
std::vector<std::string> OrderedBenchStages(const std::vector<std::string>& stages);

// What the measurements run on: one run's slice, its artifacts (not owned; the feature and
// SOM stages' configurations and the trained A-SOM) and its settings.
struct StageBenchInputs {
  const BenchSlice* slice = nullptr;
  const FeatureArtifacts* features = nullptr;
  const SomArtifacts* som = nullptr;
  EsnGrid grid;
  std::uint64_t seed = 0;  // run seed (the generate measurement's trials)
  std::string snapshot_camera = "front";
  int snapshot_width = 320;
  int snapshot_height = 240;
};

struct StageBenchOptions {
  std::vector<std::string> stages = BenchStageNames();
  std::vector<int> threads_list = {1, 2};
  int repetitions = 3;        // timed repetitions per (stage, threads), >= 1
  bool show_progress = true;  // one line per measurement on stderr
  // Untimed warm-up call before the repetitions of each (stage, threads).
  bool warmup = true;
  // Trials simulated per generate repetition (>= 14).
  int generate_trials = 56;
  // Timed repetitions of generate, the longest measurement; 0: `repetitions`.
  int generate_repetitions = 0;
  // The machine peaks (machine_peaks.h) at the same thread counts, and every stage with a
  // bounding peak set against it.
  bool machine_peaks = true;
  MachinePeakOptions peak_options;
};

struct StageMeasurement {
  std::string stage;
  std::string unit;
  int threads = 1;
  double value = 0.0;           // median of `values`
  std::vector<double> values;   // one rate per timed repetition
  std::vector<double> seconds;  // one duration per timed repetition
  double wall_seconds = 0.0;    // the whole measurement: warm-up, repetitions, untimed parts
  std::string peak;             // machine peak kernel bounding the stage (empty: none)
  double peak_fraction = -1.0;  // value in the peak's unit / the peak (< 0: not measured)
};

struct StageBenchResult {
  std::vector<StageMeasurement> throughput;    // stage order, then thread-list order
  std::map<std::string, double> scaling;       // stage -> value(2 threads) / value(1 thread)
  std::map<std::string, std::string> skipped;  // stage -> why it did not run
  report::ThroughputConfig config;             // StageBenchConfig of the inputs
  std::vector<PeakMeasurement> peaks;          // empty unless options.machine_peaks
  double setup_seconds = 0.0;                  // what the measurements read, made before them
  double peaks_seconds = 0.0;                  // the machine peaks
};

// Floating-point operations of a ridge solve with n unknowns and c right-hand sides:
// n^3 / 3 (Cholesky) + 2 n^2 c (two triangular solves per column).
double RidgeSolveFlops(double n, double c);

// The configuration the measurements run with, read from the artifacts they time:
// {tau, windows: {length, stride}, som: {arm: {rows, cols}, hand: {rows, cols}, epochs},
//  esn: {run, context, stride, warmup_steps}, ridge: {run, N},
//  slice: {trials, run_trials, frames, windows}}.
report::ThroughputConfig StageBenchConfig(const StageBenchInputs& inputs);

// Runs the measurements of `options` on `inputs`.
// @throws InputError for bad options or inputs the stages cannot use.
StageBenchResult RunStageBench(const StageBenchInputs& inputs, const StageBenchOptions& options);

// Sets results.json's `throughput` (one entry per measurement: stage, threads, unit, value,
// repetitions, values, seconds, wall_seconds), `scaling` ({stage: speed-up}),
// `throughput_config` (with the setup's and the peaks' seconds) and,
// when measured, `machine_peaks` and `peak_fractions`.
void PutMeasurements(const StageBenchResult& result, report::Results* results);

// The table printed by `nicobench bench`: stage, unit, one column per thread count,
// speed-up; with peaks, each stage's share of its peak per thread count and the peaks.
std::string StageBenchTable(const StageBenchResult& result, const std::vector<int>& threads_list);

}  // namespace nicobench::pipeline
