#include "bench/study/study_analysis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "bench/report/paper_values.h"
#include "core/common/check.h"
#include "core/esn/context.h"
#include "core/stats/paired_test.h"
#include "core/stats/sample_summary.h"

namespace nicobench::study {

namespace {

using json = nlohmann::json;
// A value of one unit, or nothing when the unit lacks a figure it needs.
using UnitValue = std::function<std::optional<double>(const UnitResult&)>;

UnitValue Metric(const std::string& key) {
  return [key](const UnitResult& u) -> std::optional<double> {
    const auto it = u.metrics.find(key);
    if (it == u.metrics.end()) return std::nullopt;
    return it->second;
  };
}

UnitValue Difference(UnitValue a, UnitValue b) {
  return [a, b](const UnitResult& u) -> std::optional<double> {
    const auto x = a(u), y = b(u);
    if (!x || !y) return std::nullopt;
    return *x - *y;
  };
}

json SummaryJson(const stats::SampleSummary& s) {
  json j = {{"n", s.n}, {"mean", s.mean}, {"sd", s.sd}};
  if (s.has_interval) {
    j["ci95"] = {s.low, s.high};
    j["t_critical"] = s.t_critical;
  } else {
    j["ci95"] = nullptr;
  }
  return j;
}

// The values of every unit of an axis, or nothing if one unit lacks the figure.
std::optional<std::vector<double>> Values(const std::vector<UnitResult>& units,
                                          const UnitValue& value) {
  std::vector<double> out;
  for (const UnitResult& u : units) {
    const auto v = value(u);
    if (!v) return std::nullopt;
    out.push_back(*v);
  }
  if (out.empty()) return std::nullopt;
  return out;
}

json FigureAxis(const std::vector<UnitResult>& units, const std::string& key,
                std::optional<double> paper) {
  const auto values = Values(units, Metric(key));
  if (!values) return nullptr;
  const stats::SampleSummary s = stats::Summarize(*values, kConfidenceLevel);
  json j = SummaryJson(s);
  j["values"] = *values;
  if (paper) j["paper_inside"] = s.Contains(*paper);
  return j;
}

struct Figure {
  std::string table, name, key;
  std::optional<double> paper;
};

std::vector<Figure> Figures(const StudyDescription& d) {
  std::vector<Figure> out;
  const report::PaperValues& paper = report::Paper();
  const char* metric_names[] = {"active", "phase_purity", "action_purity", "grasp_purity"};
  const char* shown[] = {"active", "phase purity", "action purity", "grasp purity"};
  for (const report::PaperSomRow& row : paper.som) {
    const double values[] = {row.active, row.phase_purity, row.action_purity, row.grasp_purity};
    for (int k = 0; k < 4; ++k) {
      out.push_back({"Table 1", std::string(row.map == std::string("arm") ? "A-SOM " : "H-SOM ") +
                                    shown[k],
                     std::string("table1/") + row.map + "/" + metric_names[k], values[k]});
    }
  }
  for (const std::string& run : d.grid_runs) {
    std::optional<std::array<double, 4>> pra;
    for (const report::PaperEsnRun& p : paper.esn_runs) {
      if (p.run == run) pra = p.pra;
    }
    for (std::size_t c = 0; c < esn::kContextNames.size(); ++c) {
      std::optional<double> value;
      if (pra) value = (*pra)[c];
      out.push_back({run == "R5" ? "Tables 2-3" : "Table 3",
                     run + " " + esn::kContextNames[c] + " PRA",
                     "grid/" + run + "/" + esn::kContextNames[c], value});
    }
  }
  return out;
}

struct Claim {
  int number;
  std::string id, title, comparison;
  bool directional;
  UnitValue a, b;
};

bool Has(const StudyDescription& d, Ablation a) {
  return std::find(d.ablations.begin(), d.ablations.end(), a) != d.ablations.end();
}

std::vector<Claim> Claims(const StudyDescription& d) {
  std::vector<Claim> out;
  auto gain = [](const std::string& run) {
    return Difference(Metric("grid/" + run + "/ctx-all"), Metric("grid/" + run + "/ctx-no"));
  };
  for (const std::string& run : d.grid_runs) {
    out.push_back({1, "context_gain/" + run, "Context helps at " + run,
                   run + " ctx-all - ctx-no", true, Metric("grid/" + run + "/ctx-all"),
                   Metric("grid/" + run + "/ctx-no")});
  }
  if (d.grid_runs.size() >= 2) {
    const std::string first = d.grid_runs.front(), last = d.grid_runs.back();
    out.push_back({2, "gain_shrinks", "The context gain shrinks with N",
                   "gain at " + first + " - gain at " + last, true, gain(first), gain(last)});
  }
  const std::string r = d.ablation_run;
  auto base = [&](const char* ctx) { return Metric("grid/" + r + "/" + ctx); };
  auto ablated = [&](Ablation a, const char* ctx) {
    return Metric("ablation/" + std::string(AblationName(a)) + "/" + r + "/" + ctx);
  };
  struct Pair {
    Ablation ablation;
    int number;
    const char* id;
    const char* title;
    const char* comparison;
    bool directional;
    bool base_first;
  };
  const Pair pairs[] = {
      {Ablation::kCombined, 3, "dual_vs_combined", "Two SOMs beat one combined SOM",
       "dual - combined", true, true},
      {Ablation::kRaw, 4, "som_vs_raw", "SOM primitives beat raw features (no SOM)",
       "BMU weights - raw features", true, true},
      {Ablation::kOneHot, 4, "weights_vs_one_hot",
       "BMU weight vectors beat a one-hot BMU index", "BMU weights - one-hot BMU", true, true},
      {Ablation::kArmOnly, 5, "both_vs_arm_only", "Both SOMs beat the A-SOM alone",
       "both - A-SOM only", true, true},
      {Ablation::kHandOnly, 5, "both_vs_hand_only", "Both SOMs beat the H-SOM alone",
       "both - H-SOM only", true, true},
      {Ablation::kOnline, 6, "online_vs_batch", "Online (Eq. 1) and batch training agree",
       "online - batch", false, false},
      {Ablation::kNoBias, 7, "bias", "The readout bias does not matter", "bias on - bias off",
       false, true},
  };
  for (const Pair& p : pairs) {
    if (!Has(d, p.ablation)) continue;
    if (p.ablation == Ablation::kOnline) {
      for (const char* map : {"arm", "hand"}) {
        for (const char* metric : {"active", "phase_purity", "action_purity", "grasp_purity"}) {
          const std::string key = std::string("table1/") + map + "/" + metric;
          std::string shown_metric = metric;
          std::replace(shown_metric.begin(), shown_metric.end(), '_', ' ');
          out.push_back({p.number, std::string(p.id) + "/" + key, p.title,
                         std::string(p.comparison) + ", " +
                             (map == std::string("arm") ? "A-SOM " : "H-SOM ") + shown_metric,
                         false, Metric("ablation/online/" + key), Metric(key)});
        }
      }
    }
    for (const char* ctx : kAblationContexts) {
      UnitValue a = base(ctx), b = ablated(p.ablation, ctx);
      if (!p.base_first) std::swap(a, b);
      out.push_back({p.number, std::string(p.id) + "/" + r + "/" + ctx, p.title,
                     std::string(p.comparison) + ", " + r + " " + ctx + " PRA", p.directional,
                     a, b});
    }
  }
  return out;
}

json ClaimAxis(const std::vector<UnitResult>& units, const Claim& c, std::uint64_t seed,
               int seeds) {
  const auto a = Values(units, c.a), b = Values(units, c.b);
  if (!a || !b) return nullptr;
  const stats::PairedComparison p = stats::ComparePaired(*a, *b, seed, kConfidenceLevel);
  json j = SummaryJson(p.difference);
  std::vector<double> d(a->size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = (*a)[i] - (*b)[i];
  j["differences"] = d;
  j["positive"] = p.positive;
  j["negative"] = p.negative;
  j["zero"] = p.zero;
  j["sign_test_p"] = p.sign_p;
  j["permutation_p"] = p.permutation.p_value;
  j["permutation_exact"] = p.permutation.exact;
  j["verdict"] = Verdict(c.directional, p.difference.has_interval, p.difference.low,
                         p.difference.high, seeds);
  return j;
}

json SeedList(const std::vector<UnitResult>& units) {
  json out = json::array();
  for (const UnitResult& u : units) {
    out.push_back({{"dataset_seed", u.seeds.dataset}, {"model_seed", u.seeds.model}});
  }
  return out;
}

json UnitsJson(const std::vector<UnitResult>& units) {
  json out = json::array();
  for (const UnitResult& u : units) {
    out.push_back({{"dataset_seed", u.seeds.dataset},
                   {"model_seed", u.seeds.model},
                   {"metrics", u.metrics}});
  }
  return out;
}

}  // namespace

std::string Verdict(bool directional, bool has_interval, double low, double high, int seeds) {
  const std::string unresolved = "not resolved at " + std::to_string(seeds) + " seeds";
  if (!has_interval) return unresolved;
  if (directional) {
    if (low > 0.0) return "holds";
    if (high <= 0.0) return "does not hold";
    return unresolved;
  }
  if (low >= -kEquivalenceMargin && high <= kEquivalenceMargin) return "holds";
  if (low > kEquivalenceMargin || high < -kEquivalenceMargin) return "does not hold";
  return unresolved;
}

json AnalyseStudy(const StudyDescription& d, const StudyAxes& axes) {
  json ablations = json::array();
  for (Ablation a : d.ablations) ablations.push_back(std::string(AblationName(a)));
  json figures = json::array();
  for (const Figure& f : Figures(d)) {
    json j = {{"table", f.table}, {"figure", f.name}, {"key", f.key}};
    j["paper"] = f.paper ? json(*f.paper) : json(nullptr);
    j["data"] = FigureAxis(axes.data, f.key, f.paper);
    j["model"] = FigureAxis(axes.model, f.key, f.paper);
    figures.push_back(j);
  }
  json claims = json::array();
  for (const Claim& c : Claims(d)) {
    claims.push_back({{"claim", c.number},
                      {"id", c.id},
                      {"title", c.title},
                      {"comparison", c.comparison},
                      {"kind", c.directional ? "a > b" : "a = b"},
                      {"data", ClaimAxis(axes.data, c, d.base_seed, d.seeds)},
                      {"model", ClaimAxis(axes.model, c, d.base_seed, d.seeds)}});
  }
  return {{"format", "nicobench.study"},
          {"format_version", 1},
          {"git_commit", d.git_commit},
          {"config", d.config},
          {"seeds",
           {{"base", d.base_seed},
            {"count", d.seeds},
            {"data", SeedList(axes.data)},
            {"model", SeedList(axes.model)}}},
          {"ablations", ablations},
          {"ablation_run", d.ablation_run},
          {"ablation_contexts", {kAblationContexts[0], kAblationContexts[1]}},
          {"grid_runs", d.grid_runs},
          {"interval", "two-sided 95 % Student-t interval of the mean over seeds, "
                       "mean +- t(0.975, K-1) sd / sqrt(K)"},
          {"verdict_rule",
           {{"directional", "holds if the interval's low end > 0; does not hold if its high end "
                            "<= 0; else not resolved"},
            {"no_difference", "holds if the interval lies within +-margin; does not hold if it "
                              "lies entirely outside; else not resolved"},
            {"margin", kEquivalenceMargin}}},
          {"figures", figures},
          {"claims", claims},
          {"units", {{"data", UnitsJson(axes.data)}, {"model", UnitsJson(axes.model)}}}};
}

}  // namespace nicobench::study
