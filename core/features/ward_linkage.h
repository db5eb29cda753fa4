// Ward's minimum-variance hierarchical agglomerative clustering on a condensed distance
// matrix (paper Sec. 2.2), with the linkage matrix Z in SciPy's four-column layout so it
// can be compared with `scipy.cluster.hierarchy.linkage(d, method="ward")`.
//
// Algorithm: the generic agglomerative scheme (repeatedly merge the closest pair of
// active clusters) with the Lance-Williams update for Ward's method, applied to the raw
// (not squared) input distances exactly as SciPy does:
//   d(k, i+j) = sqrt(((n_i + n_k) d(k,i)^2 + (n_j + n_k) d(k,j)^2 - n_k d(i,j)^2)
//                    / (n_i + n_j + n_k)).
// O(n^3) time and O(n^2) memory: meant for the D = 57 candidates, fine up to a few
// hundred points.
//
// Ties: among pairs at exactly the same distance, the pair with the smallest lower
// cluster id is merged first, then the one with the smallest upper cluster id (cluster ids
// as in Z: leaves 0..n-1, the cluster made by row k is n + k). SciPy's nearest-neighbour
// chain may resolve exact ties differently; without ties the two agree.
#pragma once

#include <vector>

#include "core/common/eigen_types.h"

namespace nicobench::features {

// The merge tree. Row k of z ([n-1 x 4]) merges clusters z(k,0) < z(k,1) at height
// z(k,2) into a new cluster with id n + k holding z(k,3) leaves. Ids and sizes are stored
// as doubles (SciPy's layout) and are exact integers.
struct Linkage {
  MatrixXd z;
  // Number of leaves (observations).
  Eigen::Index leaves = 0;
};

// Ward linkage of n points given their condensed distance vector (length n(n-1)/2, SciPy's
// order, see CondensedIndex in correlation.h).
// @throws InputError when the length is not n(n-1)/2 for some n >= 2, or when a distance
//         is negative or not finite.
Linkage WardLinkage(ConstRef<VectorXd> condensed_distance);

// Leaves in dendrogram order, left to right: depth-first from the root, the child in
// column 0 before the child in column 1 (SciPy's `leaves_list`).
std::vector<int> LeafOrder(const Linkage& linkage);

// Flat clusters at threshold tau: leaves whose cophenetic distance (the height of the
// merge that first joins them) is at most tau share a cluster (SciPy's
// `fcluster(Z, tau, criterion="distance")`, valid because Ward's heights are monotone).
// Labels are 0-based and numbered in order of each cluster's smallest leaf index.
// @returns per leaf, its cluster label.
// @throws InputError when tau is negative or not finite.
std::vector<int> CutAtHeight(const Linkage& linkage, double tau);

}  // namespace nicobench::features
