#include "bench/report/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace nicobench::report {
namespace {

const Rgb kAxisColor{0.15, 0.15, 0.15};
const Rgb kGridColor{0.88, 0.88, 0.88};
constexpr double kTickLength = 5.0;
constexpr double kTickFont = 11.0;
constexpr double kLabelFont = 13.0;

double NiceStep(double span, int max_ticks) {
  const double raw = span / std::max(1, max_ticks - 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double factor : {1.0, 2.0, 5.0, 10.0}) {
    if (factor * magnitude >= raw) return factor * magnitude;
  }
  return 10.0 * magnitude;
}

void WidenDegenerate(double& lo, double& hi) {
  if (!(hi > lo)) {
    const double pad = std::max(std::abs(lo) * 0.1, 0.5);
    lo -= pad;
    hi += pad;
  }
}

}  // namespace

Rect PlotArea(int width, int height, const Margins& margins) {
  return {margins.left, margins.top, std::max(1.0, width - margins.left - margins.right),
          std::max(1.0, height - margins.top - margins.bottom)};
}

double LinearScale::operator()(double value) const {
  if (d1 == d0) return (p0 + p1) / 2.0;
  return p0 + (value - d0) * (p1 - p0) / (d1 - d0);
}

std::vector<double> NiceTicks(double lo, double hi, int max_ticks) {
  WidenDegenerate(lo, hi);
  const double step = NiceStep(hi - lo, max_ticks);
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double t = first; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
    if (ticks.size() > 1000) break;
  }
  return ticks;
}

void NiceRange(double& lo, double& hi, int max_ticks) {
  WidenDegenerate(lo, hi);
  const double step = NiceStep(hi - lo, max_ticks);
  lo = std::floor(lo / step + 1e-9) * step;
  hi = std::ceil(hi / step - 1e-9) * step;
}

std::string FormatTick(double value, double step) {
  // As many decimals as the step needs to be written exactly (0.25 -> 2, 2.5 -> 1, 5 -> 0).
  int decimals = 0;
  if (step > 0.0) {
    while (decimals < 8) {
      const double scaled = step * std::pow(10.0, decimals);
      if (std::abs(scaled - std::round(scaled)) <= 1e-6 * std::max(1.0, scaled)) break;
      ++decimals;
    }
  }
  char buffer[64];
  if (std::abs(value) >= 1e6 && decimals == 0) {
    std::snprintf(buffer, sizeof(buffer), "%.3g", value);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  }
  return buffer;
}

void DrawTitle(Canvas& canvas, const std::string& title, double size) {
  canvas.Text(canvas.width() / 2.0, 10.0, title,
              {.size = size, .bold = true, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
}

void DrawXAxis(Canvas& canvas, const Rect& area, const LinearScale& scale,
               const std::vector<double>& ticks, const std::string& label) {
  canvas.Line(area.x, area.bottom(), area.right(), area.bottom(), kAxisColor, 1.0);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  for (double t : ticks) {
    const double px = scale(t);
    if (px < area.x - 0.5 || px > area.right() + 0.5) continue;
    canvas.Line(px, area.bottom(), px, area.bottom() + kTickLength, kAxisColor, 1.0);
    canvas.Text(px, area.bottom() + kTickLength + 2.0, FormatTick(t, step),
                {.size = kTickFont, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
  }
  if (!label.empty()) {
    canvas.Text(area.x + area.w / 2.0, area.bottom() + kTickLength + 20.0, label,
                {.size = kLabelFont, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
  }
}

void DrawYAxis(Canvas& canvas, const Rect& area, const LinearScale& scale,
               const std::vector<double>& ticks, const std::string& label, bool grid) {
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  double widest = 0.0;
  for (double t : ticks) {
    const double py = scale(t);
    if (py < area.y - 0.5 || py > area.bottom() + 0.5) continue;
    if (grid) canvas.Line(area.x, py, area.right(), py, kGridColor, 1.0);
    canvas.Line(area.x - kTickLength, py, area.x, py, kAxisColor, 1.0);
    const std::string text = FormatTick(t, step);
    widest = std::max(widest, canvas.TextWidth(text, kTickFont));
    canvas.Text(area.x - kTickLength - 3.0, py, text,
                {.size = kTickFont, .h_align = HAlign::kRight, .v_align = VAlign::kMiddle});
  }
  canvas.Line(area.x, area.y, area.x, area.bottom(), kAxisColor, 1.0);
  if (!label.empty()) {
    canvas.Text(area.x - kTickLength - widest - 12.0, area.y + area.h / 2.0, label,
                {.size = kLabelFont,
                 .h_align = HAlign::kCenter,
                 .v_align = VAlign::kBottom,
                 .angle_degrees = 90.0});
  }
}

namespace {

struct LegendGeometry {
  double row_height;
  double swatch;
  double column_width;
  double heading_height;
  int rows;
};

LegendGeometry ComputeLegend(Canvas& canvas, const std::vector<LegendEntry>& entries, int columns,
                             double font_size, const std::string& heading) {
  LegendGeometry g;
  g.row_height = font_size + 6.0;
  g.swatch = font_size;
  double widest = 0.0;
  for (const LegendEntry& e : entries)
    widest = std::max(widest, canvas.TextWidth(e.name, font_size));
  g.column_width = g.swatch + 6.0 + widest + 12.0;
  g.heading_height = heading.empty() ? 0.0 : g.row_height + 2.0;
  columns = std::max(1, columns);
  g.rows = static_cast<int>((entries.size() + columns - 1) / columns);
  return g;
}

}  // namespace

Rect MeasureLegend(Canvas& canvas, const std::vector<LegendEntry>& entries, int columns,
                   double font_size, const std::string& heading) {
  columns = std::max(1, columns);
  const LegendGeometry g = ComputeLegend(canvas, entries, columns, font_size, heading);
  const int used_columns = std::min<int>(columns, std::max<std::size_t>(1, entries.size()));
  double width = used_columns * g.column_width + 8.0;
  if (!heading.empty()) width = std::max(width, canvas.TextWidth(heading, font_size, true) + 16.0);
  return {0.0, 0.0, width, g.heading_height + g.rows * g.row_height + 8.0};
}

Rect DrawLegend(Canvas& canvas, double x, double y, const std::vector<LegendEntry>& entries,
                int columns, double font_size, const std::string& heading) {
  columns = std::max(1, columns);
  const LegendGeometry g = ComputeLegend(canvas, entries, columns, font_size, heading);
  Rect box = MeasureLegend(canvas, entries, columns, font_size, heading);
  box.x = x;
  box.y = y;
  canvas.FillRect(box.x, box.y, box.w, box.h, {1.0, 1.0, 1.0});
  canvas.StrokeRect(box.x + 0.5, box.y + 0.5, box.w - 1.0, box.h - 1.0, {0.6, 0.6, 0.6}, 1.0);
  if (!heading.empty()) {
    canvas.Text(x + 8.0, y + 4.0 + g.row_height / 2.0, heading,
                {.size = font_size, .bold = true, .v_align = VAlign::kMiddle});
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int column = static_cast<int>(i) / g.rows;
    const int row = static_cast<int>(i) % g.rows;
    const double cx = x + 6.0 + column * g.column_width;
    const double cy = y + 4.0 + g.heading_height + row * g.row_height + g.row_height / 2.0;
    if (entries[i].line) {
      canvas.Line(cx, cy, cx + g.swatch, cy, entries[i].color, 2.5);
    } else {
      canvas.FillRect(cx, cy - g.swatch / 2.0, g.swatch, g.swatch, entries[i].color);
    }
    canvas.Text(cx + g.swatch + 6.0, cy, entries[i].name,
                {.size = font_size, .v_align = VAlign::kMiddle});
  }
  return box;
}

void DrawColorBar(Canvas& canvas, const Rect& rect, double lo, double hi,
                  const std::string& label) {
  const int steps = std::max(2, static_cast<int>(rect.h));
  for (int i = 0; i < steps; ++i) {
    const double t = 1.0 - (i + 0.5) / steps;  // top is hi
    canvas.FillRect(rect.x, rect.y + rect.h * i / steps, rect.w, rect.h / steps + 0.6,
                    Sequential(t));
  }
  canvas.StrokeRect(rect.x, rect.y, rect.w, rect.h, kAxisColor, 1.0);
  if (!(hi > lo)) hi = lo + 1.0;
  const LinearScale scale{lo, hi, rect.bottom(), rect.y};
  const std::vector<double> ticks = NiceTicks(lo, hi, 6);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  double widest = 0.0;
  for (double t : ticks) {
    const double py = scale(t);
    if (py < rect.y - 0.5 || py > rect.bottom() + 0.5) continue;
    canvas.Line(rect.right(), py, rect.right() + 4.0, py, kAxisColor, 1.0);
    const std::string text = FormatTick(t, step);
    widest = std::max(widest, canvas.TextWidth(text, kTickFont));
    canvas.Text(rect.right() + 6.0, py, text, {.size = kTickFont, .v_align = VAlign::kMiddle});
  }
  if (!label.empty()) {
    canvas.Text(rect.right() + 14.0 + widest, rect.y + rect.h / 2.0, label,
                {.size = kLabelFont,
                 .h_align = HAlign::kCenter,
                 .v_align = VAlign::kTop,
                 .angle_degrees = 90.0});
  }
}

}  // namespace nicobench::report
