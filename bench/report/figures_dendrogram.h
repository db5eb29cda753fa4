// The feature dendrogram (Ward linkage of 1 - |Pearson r|, cut at tau): a horizontal
// dendrogram with one readable label per leaf, the cut drawn and labelled, leaves and
// their sub-trees coloured by flat cluster.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/eigen_types.h"

namespace nicobench::report {

struct DendrogramFigure {
  // SciPy linkage layout, (n - 1) x 4: child ids a, b, merge height, cluster size. Leaves are
  // 0..n-1, the cluster formed in row i is n + i.
  MatrixXd linkage;
  // n leaf names (the candidate features), in leaf id order.
  std::vector<std::string> leaf_labels;
  double tau = 0.7;
  // Optional n flat cluster ids (>= 0) per leaf; empty: computed with CutLinkage(linkage, tau).
  std::vector<int> leaf_clusters;
  // Optional n flags: selected representatives are drawn bold and marked with '*'.
  std::vector<bool> selected;
  std::string title = "Feature dendrogram (Ward linkage, distance 1 - |r|)";
  std::string distance_label = "Ward merge distance";
  int width = 1000;
  int height = 1100;
};

// Checks the linkage shape and contents for n leaves.
// @throws InputError naming the row and column that is wrong.
void ValidateLinkage(const MatrixXd& linkage, int leaves);

// Flat clusters as SciPy's fcluster(Z, tau, 'distance'): leaves joined by merges of height
// <= tau share a cluster. Ids are 0..k-1, numbered in dendrogram leaf order.
// @throws InputError if the linkage is malformed.
std::vector<int> CutLinkage(const MatrixXd& linkage, double tau);

// Leaf ids from top to bottom as the dendrogram draws them (left child first).
std::vector<int> DendrogramLeafOrder(const MatrixXd& linkage);

// Renders the dendrogram to a PNG of figure.width x figure.height pixels.
// @throws InputError on a malformed linkage, label count mismatch or write failure.
void DrawDendrogram(const DendrogramFigure& figure, const std::filesystem::path& png_path);

}  // namespace nicobench::report
