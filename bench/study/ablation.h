// The ablations of `nicobench study`: each one changes one option of an existing stage
// (SomStageOptions or EsnGrid) and is run at the ablation run (the grid's single-trial
// run, R5 in the shipped grids) with ctx-no and ctx-all.
//   combined   one SOM on the concatenated arm + hand windows, about as many neurons as
//              the two maps (side round(sqrt(K_A + K_H)): 39x39 for 35x35 + 18x18), as
//              the ESN input (EsnGrid::input.maps = combined)
//   raw        no SOM: the raw z-scored selected features at the same steps
//   one_hot    a one-hot of each map's BMU index instead of its weight vector
//   arm_only   the A-SOM alone;  hand_only  the H-SOM alone
//   online     both maps trained with the online rule (Eq. 1) instead of the batch rule;
//              Table 1 and the ESN both use the online maps
//   no_bias    the ridge readout without its bias term
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace nicobench::study {

enum class Ablation { kCombined, kRaw, kOneHot, kArmOnly, kHandOnly, kOnline, kNoBias };

inline constexpr Ablation kAllAblations[] = {Ablation::kCombined, Ablation::kRaw,
                                             Ablation::kOneHot,   Ablation::kArmOnly,
                                             Ablation::kHandOnly, Ablation::kOnline,
                                             Ablation::kNoBias};

std::string_view AblationName(Ablation ablation);

// "all", "none" (or an empty string), or a comma-separated list of names, returned in
// kAllAblations order without repeats.
// @throws InputError "--ablations: expected all, none or a list of ..., got 'x'".
std::vector<Ablation> ParseAblationList(const std::string& text);

// The side of the combined map for maps of `arm_neurons` and `hand_neurons`.
int CombinedSide(int arm_neurons, int hand_neurons);

}  // namespace nicobench::study
