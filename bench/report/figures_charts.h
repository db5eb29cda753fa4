// Generic charts: a line chart (several series, e.g. QE and TE per epoch) and a grouped
// bar chart (e.g. throughput per stage at 1 and 2 threads, or PRA per run and context).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bench/report/palette.h"

namespace nicobench::report {

// Colour of the i-th series of a chart (strong, distinct colours first).
Rgb SeriesColor(int i);

struct LineSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;  // same length as x
};

struct LineChartFigure {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<LineSeries> series;
  bool markers = true;
  std::optional<double> y_min;  // unset: from the data, widened to nice ticks
  std::optional<double> y_max;
  int width = 900;
  int height = 560;
};

// @throws InputError when there is no series, a series is empty, x and y differ in
// length, a value is not finite, or the PNG cannot be written.
void DrawLineChart(const LineChartFigure& figure, const std::filesystem::path& png_path);

struct BarChartFigure {
  std::string title;
  std::string y_label;
  std::vector<std::string> groups;          // categories along x
  std::vector<std::string> series_names;    // bars within a group (legend)
  std::vector<std::vector<double>> values;  // [series][group]
  // Optional colour per series; empty: SeriesColor(i).
  std::vector<Rgb> series_colors;
  bool value_labels = true;  // print each bar's value above it
  int value_decimals = 1;
  std::optional<double> y_min;  // unset: 0 (or the data minimum when negative)
  std::optional<double> y_max;
  int width = 900;
  int height = 560;
};

// @throws InputError on no groups or series, a shape mismatch, a non-finite value, or a
// write failure.
void DrawBarChart(const BarChartFigure& figure, const std::filesystem::path& png_path);

}  // namespace nicobench::report
