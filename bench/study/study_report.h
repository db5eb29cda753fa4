// study.md and the forest plot, drawn from study.json's document alone (so they can be
// drawn again from the file).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace nicobench::study {

// study.md: what was run, the interval table of Tables 1-3 (paper value, mean +- sd and
// the 95 % interval per seed axis, whether the paper's value is inside), the claims with
// their paired differences, p-values and verdicts, and the verdict rule.
std::string StudyMarkdown(const nlohmann::json& study);

// figures/forest.png: one row per claim comparison, the mean paired difference (points of
// PRA or purity) with its 95 % interval for each seed axis, zero and the equivalence
// margin marked.
void DrawForestPlot(const nlohmann::json& study, const std::filesystem::path& png);

}  // namespace nicobench::study
