#include "bench/study/study_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "bench/report/canvas.h"
#include "bench/report/plot.h"

namespace nicobench::study {

namespace {

using json = nlohmann::json;

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// Percent of a fraction, one decimal.
std::string Pct(double fraction) { return Format("%.1f", 100.0 * fraction); }
// Signed points of a fractional difference, two decimals.
std::string Points(double fraction) { return Format("%+.2f", 100.0 * fraction); }

std::string FigureCell(const json& axis) {
  if (axis.is_null()) return "n/a";
  std::string s = Pct(axis["mean"]) + " ± " + Pct(axis["sd"]);
  if (!axis["ci95"].is_null()) s += " [" + Pct(axis["ci95"][0]) + ", " + Pct(axis["ci95"][1]) + "]";
  return s;
}

std::string InsideCell(const json& axis) {
  if (axis.is_null() || !axis.contains("paper_inside")) return "";
  return axis["paper_inside"].get<bool>() ? "yes" : "no";
}

std::string ClaimCell(const json& axis) {
  if (axis.is_null()) return "n/a";
  std::string s = Points(axis["mean"]);
  if (!axis["ci95"].is_null()) {
    s += " [" + Points(axis["ci95"][0]) + ", " + Points(axis["ci95"][1]) + "]";
  }
  return s;
}

std::string PCell(const json& axis) {
  if (axis.is_null()) return "";
  return Format("%.3g", axis["sign_test_p"].get<double>()) + " / " +
         Format("%.3g", axis["permutation_p"].get<double>());
}

std::string VerdictCell(const json& axis) {
  return axis.is_null() ? "n/a" : axis["verdict"].get<std::string>();
}

}  // namespace

std::string StudyMarkdown(const json& s) {
  std::ostringstream o;
  const int k = s["seeds"]["count"];
  o << "# nicobench study\n\n";
  o << "Commit `" << s["git_commit"].get<std::string>() << "`, preset `"
    << s["config"]["preset"].get<std::string>() << "`, " << s["config"]["trials"].get<int>()
    << " trials, " << k << " seeds from " << s["seeds"]["base"].get<std::uint64_t>()
    << " on each axis:\n\n"
    << "- **data**: dataset seed base+k (a new simulated dataset each), model seed base;\n"
    << "- **model**: dataset seed base, model seed base+k (window stratification, SOM "
       "initialisation, ESN split and reservoirs).\n\n"
    << "Ablations: " << (s["ablations"].empty() ? std::string("none") : s["ablations"].dump())
    << ", at " << s["ablation_run"].get<std::string>() << " with ctx-no and ctx-all. "
    << "Intervals: " << s["interval"].get<std::string>() << ".\n\n";

  o << "## Tables 1-3 over seeds\n\n"
    << "Percent; mean ± sd [95 % interval]; *inside*: the paper's value lies in the "
       "interval.\n\n"
    << "| table | figure | paper | data seeds | inside | model seeds | inside |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (const json& f : s["figures"]) {
    o << "| " << f["table"].get<std::string>() << " | " << f["figure"].get<std::string>()
      << " | " << (f["paper"].is_null() ? std::string("") : Pct(f["paper"])) << " | "
      << FigureCell(f["data"]) << " | " << InsideCell(f["data"]) << " | "
      << FigureCell(f["model"]) << " | " << InsideCell(f["model"]) << " |\n";
  }

  o << "\n## The paper's claims\n\n"
    << "Paired differences a - b over the seeds of each axis, in points (percent); "
       "p: two-sided sign test / exact sign-flip permutation test.\n\n"
    << "| # | claim | a - b | data: mean [95 %] | p | verdict | model: mean [95 %] | p | "
       "verdict |\n"
    << "|---|---|---|---|---|---|---|---|---|\n";
  for (const json& c : s["claims"]) {
    o << "| " << c["claim"].get<int>() << " | " << c["title"].get<std::string>() << " | "
      << c["comparison"].get<std::string>() << " | " << ClaimCell(c["data"]) << " | "
      << PCell(c["data"]) << " | " << VerdictCell(c["data"]) << " | " << ClaimCell(c["model"])
      << " | " << PCell(c["model"]) << " | " << VerdictCell(c["model"]) << " |\n";
  }
  const double margin = s["verdict_rule"]["margin"];
  o << "\n**Verdict rule** (per axis, on the 95 % t-interval [lo, hi] of the mean "
       "difference):\n"
    << "- claims *a > b* (1-5): **holds** if lo > 0; **does not hold** if hi <= 0; else "
       "**not resolved at " << k << " seeds**;\n"
    << "- claims *a = b* (6, 7: a substitution that should not matter): **holds** if the "
       "interval lies within ±"
    << Points(margin).substr(1) << " points; **does not hold** if it lies entirely outside; "
       "else not resolved.\n\n"
    << "The margin is one point, the smallest difference the paper draws a conclusion from "
       "(ctx-all over ctx-no at N = 300). The p-values are shown, not used: with " << k
    << " seeds neither test can go below " << Format("%.3g", std::min(1.0, 2.0 / std::pow(2.0, k)))
    << ".\n\n"
    << "![forest plot](figures/forest.png)\n";
  return o.str();
}

void DrawForestPlot(const json& s, const std::filesystem::path& png) {
  using namespace report;
  const json& claims = s["claims"];
  const int rows = std::max<int>(1, static_cast<int>(claims.size()));
  constexpr double kRow = 22.0;
  const double label_width = 330.0;
  const int width = 1000;
  const int height = static_cast<int>(90 + rows * kRow + 60);
  Canvas canvas(width, height);
  DrawTitle(canvas, "Paired differences over seeds (95 % t-intervals), points");
  const Rect area{label_width, 50.0, width - label_width - 30.0, rows * kRow};
  // The x range: every interval, zero and the margin.
  const double margin = 100.0 * s["verdict_rule"]["margin"].get<double>();
  double lo = -margin, hi = margin;
  for (const json& c : claims) {
    for (const char* axis : {"data", "model"}) {
      const json& a = c[axis];
      if (a.is_null()) continue;
      lo = std::min(lo, 100.0 * a["mean"].get<double>());
      hi = std::max(hi, 100.0 * a["mean"].get<double>());
      if (!a["ci95"].is_null()) {
        lo = std::min(lo, 100.0 * a["ci95"][0].get<double>());
        hi = std::max(hi, 100.0 * a["ci95"][1].get<double>());
      }
    }
  }
  NiceRange(lo, hi, 8);
  const LinearScale x{lo, hi, area.x, area.right()};
  const std::vector<double> ticks = NiceTicks(lo, hi, 8);
  for (double t : ticks) canvas.Line(x(t), area.y, x(t), area.bottom(), Rgb{0.92, 0.92, 0.92}, 1);
  const Rgb grey{0.55, 0.55, 0.55};
  canvas.Line(x(0.0), area.y, x(0.0), area.bottom(), Rgb{0, 0, 0}, 1.2);
  for (double m : {-margin, margin}) {
    for (double y = area.y; y < area.bottom(); y += 8) {
      canvas.Line(x(m), y, x(m), std::min(y + 4, area.bottom()), grey, 1);
    }
  }
  const Rgb colors[] = {DistinctColor(0), DistinctColor(1)};
  for (std::size_t i = 0; i < claims.size(); ++i) {
    const json& c = claims[i];
    const double y = area.y + (i + 0.5) * kRow;
    TextStyle label;
    label.size = 11;
    label.h_align = HAlign::kRight;
    label.v_align = VAlign::kMiddle;
    canvas.Text(area.x - 8, y,
                std::to_string(c["claim"].get<int>()) + ". " + c["comparison"].get<std::string>(),
                label);
    int k = 0;
    for (const char* axis : {"data", "model"}) {
      const json& a = c[axis];
      const double yy = y + (k == 0 ? -4.0 : 4.0);
      if (!a.is_null()) {
        if (!a["ci95"].is_null()) {
          canvas.Line(x(100.0 * a["ci95"][0].get<double>()), yy,
                      x(100.0 * a["ci95"][1].get<double>()), yy, colors[k], 2);
        }
        canvas.FillCircle(x(100.0 * a["mean"].get<double>()), yy, 3.5, colors[k]);
      }
      ++k;
    }
  }
  DrawXAxis(canvas, area, x, ticks, "a - b (points); dashed: the equivalence margin");
  DrawLegend(canvas, area.x + 8, area.bottom() + 42,
             {{"data seeds (new dataset each)", colors[0], true},
              {"model seeds (one dataset)", colors[1], true}},
             2);
  canvas.WritePng(png);
}

}  // namespace nicobench::study
