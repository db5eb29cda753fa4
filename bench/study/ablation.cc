#include "bench/study/ablation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/check.h"

namespace nicobench::study {

std::string_view AblationName(Ablation ablation) {
  switch (ablation) {
    case Ablation::kCombined:
      return "combined";
    case Ablation::kRaw:
      return "raw";
    case Ablation::kOneHot:
      return "one_hot";
    case Ablation::kArmOnly:
      return "arm_only";
    case Ablation::kHandOnly:
      return "hand_only";
    case Ablation::kOnline:
      return "online";
    case Ablation::kNoBias:
      return "no_bias";
  }
  return "?";
}

std::vector<Ablation> ParseAblationList(const std::string& text) {
  if (text == "all") return {std::begin(kAllAblations), std::end(kAllAblations)};
  std::vector<bool> wanted(std::size(kAllAblations), false);
  if (text != "none") {
    std::stringstream in(text);
    std::string name;
    while (std::getline(in, name, ',')) {
      const auto* it = std::find_if(std::begin(kAllAblations), std::end(kAllAblations),
                                    [&](Ablation a) { return AblationName(a) == name; });
      NB_THROW_UNLESS(it != std::end(kAllAblations),
                      "--ablations: expected all, none or a comma-separated list of combined, "
                      "raw, one_hot, arm_only, hand_only, online, no_bias, got '"
                          << name << "'");
      wanted[it - std::begin(kAllAblations)] = true;
    }
  }
  std::vector<Ablation> out;
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    if (wanted[i]) out.push_back(kAllAblations[i]);
  }
  return out;
}

int CombinedSide(int arm_neurons, int hand_neurons) {
  return static_cast<int>(std::lround(std::sqrt(static_cast<double>(arm_neurons + hand_neurons))));
}

}  // namespace nicobench::study
