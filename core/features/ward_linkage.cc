#include "core/features/ward_linkage.h"

#include <cmath>
#include <numeric>

#include "core/common/check.h"
#include "core/features/correlation.h"

namespace nicobench::features {
namespace {

// Lance-Williams update for Ward's method, written as SciPy's `_hierarchy_distance_update`
// writes it so that results agree to the last bits where possible.
double WardUpdate(double d_xi, double d_yi, double d_xy, double size_x, double size_y,
                  double size_i) {
  const double t = 1.0 / (size_x + size_y + size_i);
  const double squared = (size_i + size_x) * t * d_xi * d_xi + (size_i + size_y) * t * d_yi * d_yi -
                         size_i * t * d_xy * d_xy;
  return std::sqrt(std::max(squared, 0.0));
}

// Number of points n with n(n-1)/2 == length, or -1.
Eigen::Index PointsForCondensedLength(Eigen::Index length) {
  const auto n = static_cast<Eigen::Index>(std::llround((1.0 + std::sqrt(1.0 + 8.0 * length)) / 2));
  return n * (n - 1) / 2 == length ? n : -1;
}

int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

Linkage WardLinkage(ConstRef<VectorXd> condensed_distance) {
  const Eigen::Index length = condensed_distance.size();
  const Eigen::Index n = PointsForCondensedLength(length);
  NB_THROW_UNLESS(n >= 2,
                  "ward linkage: condensed distances: expected length n(n-1)/2 for some "
                  "n >= 2, got "
                      << length);
  for (Eigen::Index k = 0; k < length; ++k) {
    const double v = condensed_distance(k);
    NB_THROW_UNLESS(std::isfinite(v) && v >= 0.0, "ward linkage: condensed distance "
                                                      << k << ": expected finite and >= 0, got "
                                                      << v);
  }

  // Square working copy; slot s holds one active cluster. A merge reuses the lower slot.
  MatrixXd dist(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    dist(i, i) = 0.0;
    for (Eigen::Index j = i + 1; j < n; ++j) {
      dist(i, j) = dist(j, i) = condensed_distance(CondensedIndex(n, i, j));
    }
  }
  std::vector<Eigen::Index> id(n), size(n, 1);
  std::iota(id.begin(), id.end(), Eigen::Index{0});
  std::vector<bool> active(n, true);

  Linkage linkage;
  linkage.leaves = n;
  linkage.z.resize(n - 1, 4);
  for (Eigen::Index step = 0; step < n - 1; ++step) {
    // Closest pair; exact ties go to the smallest (lower id, upper id).
    Eigen::Index best_a = -1, best_b = -1;
    double best = INFINITY;
    Eigen::Index best_lo = 0, best_hi = 0;
    for (Eigen::Index a = 0; a < n; ++a) {
      if (!active[a]) continue;
      for (Eigen::Index b = a + 1; b < n; ++b) {
        if (!active[b]) continue;
        const Eigen::Index lo = std::min(id[a], id[b]), hi = std::max(id[a], id[b]);
        const double d = dist(a, b);
        if (best_a < 0 || d < best ||
            (d == best && (lo < best_lo || (lo == best_lo && hi < best_hi)))) {
          best_a = a;
          best_b = b;
          best = d;
          best_lo = lo;
          best_hi = hi;
        }
      }
    }
    NB_DEMAND(best_a >= 0);

    const double size_a = static_cast<double>(size[best_a]);
    const double size_b = static_cast<double>(size[best_b]);
    for (Eigen::Index k = 0; k < n; ++k) {
      if (!active[k] || k == best_a || k == best_b) continue;
      const double updated = WardUpdate(dist(best_a, k), dist(best_b, k), best, size_a, size_b,
                                        static_cast<double>(size[k]));
      dist(best_a, k) = dist(k, best_a) = updated;
    }
    linkage.z(step, 0) = static_cast<double>(best_lo);
    linkage.z(step, 1) = static_cast<double>(best_hi);
    linkage.z(step, 2) = best;
    linkage.z(step, 3) = size_a + size_b;
    active[best_b] = false;
    id[best_a] = n + step;
    size[best_a] += size[best_b];
  }
  return linkage;
}

std::vector<int> LeafOrder(const Linkage& linkage) {
  const Eigen::Index n = linkage.leaves;
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(n));
  if (n == 1) return {0};
  std::vector<Eigen::Index> stack = {2 * n - 2};
  while (!stack.empty()) {
    const Eigen::Index node = stack.back();
    stack.pop_back();
    if (node < n) {
      order.push_back(static_cast<int>(node));
      continue;
    }
    const Eigen::Index row = node - n;
    // Push the right child first so the left one is visited first.
    stack.push_back(static_cast<Eigen::Index>(linkage.z(row, 1)));
    stack.push_back(static_cast<Eigen::Index>(linkage.z(row, 0)));
  }
  NB_DEMAND(static_cast<Eigen::Index>(order.size()) == n);
  return order;
}

std::vector<int> CutAtHeight(const Linkage& linkage, double tau) {
  NB_THROW_UNLESS(std::isfinite(tau) && tau >= 0.0,
                  "cut: tau: expected a finite threshold >= 0, got " << tau);
  const Eigen::Index n = linkage.leaves;
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  // A leaf standing for every cluster id, so merges can be applied as unions of leaves.
  std::vector<int> some_leaf(static_cast<std::size_t>(2 * n - 1));
  std::iota(some_leaf.begin(), some_leaf.begin() + n, 0);
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    const auto a = static_cast<Eigen::Index>(linkage.z(k, 0));
    const auto b = static_cast<Eigen::Index>(linkage.z(k, 1));
    some_leaf[n + k] = some_leaf[a];
    if (linkage.z(k, 2) <= tau) {
      parent[Find(parent, some_leaf[a])] = Find(parent, some_leaf[b]);
    }
  }
  std::vector<int> label_of_root(static_cast<std::size_t>(n), -1);
  std::vector<int> labels(static_cast<std::size_t>(n));
  int next = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const int root = Find(parent, static_cast<int>(i));
    if (label_of_root[root] < 0) label_of_root[root] = next++;
    labels[i] = label_of_root[root];
  }
  return labels;
}

}  // namespace nicobench::features
