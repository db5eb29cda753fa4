// Feature selection from the Ward tree (paper Sec. 2.2): cut the dendrogram at tau, keep
// one representative per flat cluster, split the kept features into the arm set (A-SOM
// input) and the hand set (H-SOM input) by their group's side.
//
// Representative rule: in each cluster, the member with the highest mean |r| to the other
// members of its cluster (the most "central" one, which stands best for the others); a
// singleton represents itself; exact ties go to the lowest candidate index. Constant
// candidates (see CorrelationResult) are never chosen; a cluster made only of constant
// candidates has no representative and is reported as such.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/features/ward_linkage.h"

namespace nicobench::features {

// Which model a candidate feeds, fixed by its column group (see the dataset schema):
// arm = arm joint velocities, TCP velocities, palm pose; hand = finger joints, aperture;
// context = object state (not a SOM input).
enum class FeatureSide { kArm, kHand, kContext };

// "arm", "hand" or "context".
const char* FeatureSideName(FeatureSide side);

struct FeatureSelection {
  double tau = 0.0;
  // Per candidate: its 0-based flat cluster (numbered by smallest member index).
  std::vector<int> cluster_of;
  // Per cluster: its members (ascending candidate index) and its representative
  // (a candidate index, or -1 when every member is constant).
  std::vector<std::vector<int>> clusters;
  std::vector<int> representative;
  // Kept candidates, ascending candidate index, and their split by side.
  std::vector<int> selected;
  std::vector<int> arm;
  std::vector<int> hand;
  std::vector<int> context;
};

// Cuts `linkage` at `tau` and picks the representatives.
// @param linkage   Ward tree over the D candidates.
// @param abs_r     [D x D] |Pearson r| of the candidates.
// @param sides     D sides, one per candidate.
// @param constant  D flags, true for a constant candidate (never selected); may be empty
//                  (no candidate constant).
// @throws InputError when the sizes disagree or tau is negative or not finite.
FeatureSelection SelectFeatures(const Linkage& linkage, ConstRef<MatrixXd> abs_r,
                                std::span<const FeatureSide> sides, double tau,
                                const std::vector<bool>& constant = {});

}  // namespace nicobench::features
