// The shared plotting layer on top of Canvas: margins and plot areas, linear scales with
// "nice" ticks, axes with tick labels and axis labels, titles, legend boxes, colour bars.
#pragma once

#include <string>
#include <vector>

#include "bench/report/canvas.h"
#include "bench/report/palette.h"

namespace nicobench::report {

// A rectangle in pixels.
struct Rect {
  double x = 0.0;
  double y = 0.0;
  double w = 0.0;
  double h = 0.0;
  double right() const { return x + w; }
  double bottom() const { return y + h; }
  bool Contains(double px, double py) const {
    return px >= x && px <= x + w && py >= y && py <= y + h;
  }
};

struct Margins {
  double left = 70.0;
  double top = 50.0;
  double right = 20.0;
  double bottom = 55.0;
};

// The canvas minus the margins.
Rect PlotArea(int width, int height, const Margins& margins);

// Maps the data interval [d0, d1] linearly onto the pixel interval [p0, p1].
struct LinearScale {
  double d0 = 0.0;
  double d1 = 1.0;
  double p0 = 0.0;
  double p1 = 1.0;
  double operator()(double value) const;
};

// Round tick positions covering [lo, hi] (1, 2, 5 x 10^k steps), at most about
// `max_ticks` of them. A degenerate interval gets a small one around it.
std::vector<double> NiceTicks(double lo, double hi, int max_ticks);
// The interval [lo, hi] widened to the enclosing nice ticks.
void NiceRange(double& lo, double& hi, int max_ticks);
// Tick label text with as many decimals as the tick step needs.
std::string FormatTick(double value, double step);

// Draws the figure title centred at the top.
void DrawTitle(Canvas& canvas, const std::string& title, double size = 16.0);

// A bottom x axis and a left y axis along `area` with ticks, tick labels and axis labels.
// Tick positions are in data units, mapped with the scales.
void DrawXAxis(Canvas& canvas, const Rect& area, const LinearScale& scale,
               const std::vector<double>& ticks, const std::string& label);
void DrawYAxis(Canvas& canvas, const Rect& area, const LinearScale& scale,
               const std::vector<double>& ticks, const std::string& label, bool grid = true);

// One legend row: a coloured swatch (or line) and a name.
struct LegendEntry {
  std::string name;
  Rgb color;
  bool line = false;  // a short line instead of a filled square
};

// Draws a framed legend box with its top-left corner at (x, y), `columns` columns,
// rows of `row_height` pixels. Returns the box drawn.
Rect DrawLegend(Canvas& canvas, double x, double y, const std::vector<LegendEntry>& entries,
                int columns = 1, double font_size = 11.0, const std::string& heading = "");
// The size DrawLegend would need.
Rect MeasureLegend(Canvas& canvas, const std::vector<LegendEntry>& entries, int columns = 1,
                   double font_size = 11.0, const std::string& heading = "");

// A vertical colour bar in `rect` from `lo` (bottom) to `hi` (top) with the Sequential map,
// ticks on its right and a rotated label.
void DrawColorBar(Canvas& canvas, const Rect& rect, double lo, double hi, const std::string& label);

}  // namespace nicobench::report
