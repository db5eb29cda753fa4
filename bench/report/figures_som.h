// Figures of a trained SOM grid (row 0 at the top, column 0 at the left; a neuron is
// row-major index row * cols + col): the dominant-label map (paper Figs. 2-3), the
// U-matrix, and the BMU trajectory of one trial (paper Fig. 4).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bench/report/palette.h"
#include "bench/report/plot.h"
#include "core/common/eigen_types.h"

namespace nicobench::report {

struct SomLabelMapFigure {
  int rows = 0;
  int cols = 0;
  // rows * cols dominant labels, row-major; -1 marks a dead neuron (drawn grey with an x).
  std::vector<int> labels;
  // Optional rows * cols purities in [0, 1] (share of the neuron's samples with its
  // dominant label); shades the cell and, if room, prints the percentage.
  std::vector<double> purity;
  // Names of the labels 0..k-1 for the legend (k <= the palette's size).
  std::vector<std::string> label_names;
  PaletteKind palette = PaletteKind::kPhase;
  bool purity_shading = true;
  bool purity_numbers = true;
  std::string title = "A-SOM dominant phase per neuron";
  // Shown in the title; if unset it is the mean purity over active neurons (when given).
  std::optional<double> mean_purity;
  int width = 1100;
  int height = 820;
};

// Where the grid of a label map (or U-matrix or trajectory) lands: the grid rectangle
// and the side of one square cell, in pixels. Tests use it to find cell centres.
struct GridLayout {
  Rect grid;
  double cell = 0.0;
  Rect CellRect(int row, int col) const {
    return {grid.x + col * cell, grid.y + row * cell, cell, cell};
  }
};

// The layout DrawSomLabelMap uses. @throws InputError on bad rows/cols.
GridLayout SomLabelMapLayout(const SomLabelMapFigure& figure);

// @throws InputError on a size mismatch, a label outside -1..k-1 or the palette, a purity
// outside [0, 1], or a write failure.
void DrawSomLabelMap(const SomLabelMapFigure& figure, const std::filesystem::path& png_path);

struct UMatrixFigure {
  // rows x cols: per neuron the mean distance of its weight vector to its grid neighbours.
  MatrixXd values;
  std::string title = "A-SOM U-matrix";
  std::string value_label = "mean distance to grid neighbours";
  int width = 900;
  int height = 780;
};

GridLayout UMatrixLayout(const UMatrixFigure& figure);

// @throws InputError on an empty or non-finite matrix, or a write failure.
void DrawUMatrix(const UMatrixFigure& figure, const std::filesystem::path& png_path);

struct BmuTrajectoryFigure {
  int rows = 0;
  int cols = 0;
  // The BMU (row, col) per step, in time order.
  std::vector<std::pair<int, int>> bmu;
  // The ground-truth phase per step (same length), indices into phase_names.
  std::vector<int> phase;
  std::vector<std::string> phase_names;
  // A numbered marker every `marker_every` steps (and at the first and last step).
  int marker_every = 5;
  // The step number of bmu[0] in marker labels (e.g. the trial's first post-warm-up step).
  int first_step = 0;
  // Optional rows * cols dominant labels drawn faintly behind the path (-1 = dead).
  std::vector<int> background_labels;
  std::string title = "A-SOM BMU trajectory";
  int width = 1100;
  int height = 820;
};

GridLayout BmuTrajectoryLayout(const BmuTrajectoryFigure& figure);

// Title: "<title>: <steps> steps, <unique> unique neurons".
// @throws InputError on empty or mismatched data, a BMU off the grid, a phase out of range.
void DrawBmuTrajectory(const BmuTrajectoryFigure& figure, const std::filesystem::path& png_path);

// Number of distinct neurons in a BMU sequence.
int UniqueNeurons(const std::vector<std::pair<int, int>>& bmu);

}  // namespace nicobench::report
