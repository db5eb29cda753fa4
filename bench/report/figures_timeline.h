// The per-step phase timeline of one trial (paper Fig. 5): top, the ground truth and
// each prediction track as coloured bands (errors marked); middle and bottom, the phase
// distribution of the active A-SOM and H-SOM neuron at each step as stacked bars.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/eigen_types.h"

namespace nicobench::report {

struct PredictionTrack {
  std::string name;         // e.g. "ctx-no"
  std::vector<int> labels;  // predicted phase per step
};

struct PhaseTimelineFigure {
  std::vector<int> ground_truth;             // phase per step, indices into phase_names
  std::vector<PredictionTrack> predictions;  // e.g. ctx-no and ctx-all
  // steps x phases: per step the label distribution of the BMU (counts or fractions;
  // each row is normalised to sum 1 for drawing, an all-zero row is drawn empty).
  MatrixXd arm_distribution;
  MatrixXd hand_distribution;
  std::vector<std::string> phase_names;
  int first_step = 0;  // the step number of index 0 (x axis)
  std::string title = "Phase recognition timeline";
  int width = 1400;
  int height = 900;
};

// Accuracy of `predicted` against `truth`: matching steps / steps. @pre equal, non-zero sizes.
double TrackAccuracy(const std::vector<int>& truth, const std::vector<int>& predicted);

// Title: "<title>: <track> 98.4 % (63/64), ...".
// @throws InputError on empty or mismatched data, labels out of range, negative or
// non-finite distribution entries, or a write failure.
void DrawPhaseTimeline(const PhaseTimelineFigure& figure, const std::filesystem::path& png_path);

}  // namespace nicobench::report
