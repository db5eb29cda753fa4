// Windowing (paper Sec. 2.3): windows of W frames with stride S inside each trial, each
// represented by its per-feature mean, labelled from its central frame; and the action
// stratification that subsamples every action down to the smallest action's window count.
//
// A trial of L frames has floor((L - W) / S) + 1 windows when L >= W, none otherwise;
// window k starts at frame k*S of its trial (counted from the trial's first frame) and its
// central frame is start + W/2 (frame 15 of 30). Windows never cross trial boundaries.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"

namespace nicobench::windowing {

struct WindowParams {
  int width = 30;   // W, frames
  int stride = 15;  // S, frames
};

// Where the trials are in the frame matrix: trial t owns the frame columns
// [start[t], start[t] + length[t]).
struct TrialSpans {
  std::span<const std::int64_t> start;
  std::span<const std::int64_t> length;
};

// Per-frame labels (one entry per frame column): phase (0..26), action (0..6), grasp (0..5).
struct FrameLabels {
  std::span<const std::int32_t> phase;
  std::span<const std::int32_t> action;
  std::span<const std::int32_t> grasp;
};

// Windows in trial order, then start order within a trial.
struct Windows {
  int width = 0;
  int stride = 0;
  // [features x windows], one window's per-feature mean per column (rows in the order of
  // the feature rows given to MakeWindows).
  MatrixXf features;
  // Per window.
  std::vector<std::int32_t> trial;  // trial index
  std::vector<std::int32_t> start;  // first frame, counted from the trial's first frame
  std::vector<std::int32_t> phase;  // labels of the central frame start + W/2
  std::vector<std::int32_t> action;
  std::vector<std::int32_t> grasp;

  Eigen::Index size() const { return features.cols(); }
};

// Windows of a trial of `length` frames.
// @throws InputError when width < 1, stride < 1 or length < 0.
Eigen::Index WindowsPerTrial(std::int64_t length, const WindowParams& params);

// Cuts every trial into windows and averages the rows `feature_rows` of `frames` over
// each window (accumulated in double, stored as float).
// @param frames        [variables x frames], one frame per column.
// @param feature_rows  row indices into `frames` of the features to average.
// @param trials        one span per trial, inside [0, frames.cols()).
// @param labels        per-frame labels, each of length frames.cols().
// @throws InputError on bad parameters, out-of-range rows or spans, or label arrays of
//         the wrong length.
Windows MakeWindows(ConstRef<MatrixXf> frames, std::span<const int> feature_rows,
                    const TrialSpans& trials, const FrameLabels& labels, const WindowParams& params,
                    const Parallelism& parallelism);

// Action stratification: indices (ascending) of the windows to keep so that every action
// that has windows keeps exactly as many as the smallest such action. For each action in
// ascending order its window indices are shuffled with one Rng(seed,
// Stream::kWindowStratification) and the first m are kept. Actions without windows are
// ignored (they cannot be balanced).
// @param action  per window, its action label (>= 0).
// @throws InputError on a negative label.
std::vector<Eigen::Index> StratifyByAction(std::span<const std::int32_t> action,
                                           std::uint64_t seed);

// The windows at `indices` (in that order).
// @throws InputError on an out-of-range index.
Windows SelectWindows(const Windows& windows, std::span<const Eigen::Index> indices);

}  // namespace nicobench::windowing
