#include "core/features/ward_linkage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <vector>

#include "core/common/check.h"
#include "core/common/random.h"
#include "core/features/correlation.h"

namespace nicobench::features {
namespace {

// Condensed Euclidean distances between the columns of `points` ([dims x n]).
VectorXd EuclideanCondensed(const MatrixXd& points) {
  const Eigen::Index n = points.cols();
  VectorXd d(n * (n - 1) / 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      d(CondensedIndex(n, i, j)) = (points.col(i) - points.col(j)).norm();
    }
  }
  return d;
}

VectorXd Condensed1D(const std::vector<double>& x) {
  MatrixXd points(1, static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) points(0, static_cast<Eigen::Index>(i)) = x[i];
  return EuclideanCondensed(points);
}

void ExpectRow(const Linkage& l, Eigen::Index row, double a, double b, double height, double size) {
  EXPECT_EQ(l.z(row, 0), a) << "row " << row;
  EXPECT_EQ(l.z(row, 1), b) << "row " << row;
  EXPECT_NEAR(l.z(row, 2), height, 1e-12) << "row " << row;
  EXPECT_EQ(l.z(row, 3), size) << "row " << row;
}

// Four points on a line at 0, 1, 3, 7:
//   d01 = 1, d02 = 3, d03 = 7, d12 = 2, d13 = 6, d23 = 4.
// 1. Closest pair (0,1) at 1 -> cluster 4 (size 2). Lance-Williams with n_0 = n_1 = n_k = 1:
//      d(2,4) = sqrt((2*3^2 + 2*2^2 - 1*1^2) / 3) = sqrt(25/3)  = 2.8868
//      d(3,4) = sqrt((2*7^2 + 2*6^2 - 1*1^2) / 3) = sqrt(169/3) = 7.5056
// 2. Closest of {d(2,4) = 2.887, d(3,4) = 7.506, d(2,3) = 4} is (2,4) -> cluster 5 (size 3):
//      d(3,5) = sqrt(((1+2)*169/3 + (1+1)*4^2 - 1*25/3) / 4) = sqrt(578/12) = 6.9402
// 3. (3,5) at sqrt(578/12) -> cluster 6 (size 4).
// Cross-check with Ward's definition sqrt(2 n_A n_B / (n_A + n_B)) |c_A - c_B|:
//   step 2: sqrt(4/3) * |0.5 - 3| = 2.8868; step 3: sqrt(6/4) * |4/3 - 7| = 6.9402.
TEST(WardLinkageTest, HandWorkedFourPoints) {
  const Linkage l = WardLinkage(Condensed1D({0, 1, 3, 7}));
  ASSERT_EQ(l.z.rows(), 3);
  EXPECT_EQ(l.leaves, 4);
  ExpectRow(l, 0, 0, 1, 1.0, 2);
  ExpectRow(l, 1, 2, 4, std::sqrt(25.0 / 3.0), 3);
  ExpectRow(l, 2, 3, 5, std::sqrt(578.0 / 12.0), 4);
  EXPECT_EQ(LeafOrder(l), (std::vector<int>{3, 2, 0, 1}));
}

// Five points at 0, 1, 2, 10, 11, with a three-way tie at distance 1: (0,1), (1,2), (3,4).
// 1. Tie rule (smallest lower id, then upper id): (0,1) at 1 -> cluster 5.
//      d(2,5) = sqrt((2*2^2 + 2*1^2 - 1) / 3) = sqrt(3)
// 2. (3,4) at 1 (still the closest, sqrt(3) > 1) -> cluster 6.
// 3. (2,5) at sqrt(3) -> cluster 7 (size 3, centroid 1).
// 4. (6,7): Ward between {10,11} and {0,1,2}: sqrt(2*2*3/5) * |10.5 - 1| = sqrt(2.4) * 9.5.
TEST(WardLinkageTest, HandWorkedFivePointsWithTies) {
  const Linkage l = WardLinkage(Condensed1D({0, 1, 2, 10, 11}));
  ASSERT_EQ(l.z.rows(), 4);
  ExpectRow(l, 0, 0, 1, 1.0, 2);
  ExpectRow(l, 1, 3, 4, 1.0, 2);
  ExpectRow(l, 2, 2, 5, std::sqrt(3.0), 3);
  ExpectRow(l, 3, 6, 7, std::sqrt(2.4) * 9.5, 5);
  EXPECT_EQ(LeafOrder(l), (std::vector<int>{3, 4, 2, 0, 1}));
}

// Brute-force Ward on Euclidean points from its definition (centroids and sizes):
// Lance-Williams must give exactly this tree.
MatrixXd BruteForceWard(const MatrixXd& points) {
  const Eigen::Index n = points.cols();
  std::vector<VectorXd> centroid;
  std::vector<double> size;
  std::vector<Eigen::Index> id;
  for (Eigen::Index i = 0; i < n; ++i) {
    centroid.push_back(points.col(i));
    size.push_back(1);
    id.push_back(i);
  }
  MatrixXd z(n - 1, 4);
  for (Eigen::Index step = 0; step < n - 1; ++step) {
    std::size_t best_a = 0, best_b = 1;
    double best = INFINITY;
    for (std::size_t a = 0; a < centroid.size(); ++a) {
      for (std::size_t b = a + 1; b < centroid.size(); ++b) {
        const double w = std::sqrt(2 * size[a] * size[b] / (size[a] + size[b])) *
                         (centroid[a] - centroid[b]).norm();
        if (w < best) {
          best = w;
          best_a = a;
          best_b = b;
        }
      }
    }
    z(step, 0) = static_cast<double>(std::min(id[best_a], id[best_b]));
    z(step, 1) = static_cast<double>(std::max(id[best_a], id[best_b]));
    z(step, 2) = best;
    z(step, 3) = size[best_a] + size[best_b];
    centroid[best_a] = (size[best_a] * centroid[best_a] + size[best_b] * centroid[best_b]) /
                       (size[best_a] + size[best_b]);
    size[best_a] += size[best_b];
    id[best_a] = n + step;
    centroid.erase(centroid.begin() + static_cast<std::ptrdiff_t>(best_b));
    size.erase(size.begin() + static_cast<std::ptrdiff_t>(best_b));
    id.erase(id.begin() + static_cast<std::ptrdiff_t>(best_b));
  }
  return z;
}

TEST(WardLinkageTest, MatchesCentroidDefinitionOnRandomEuclideanPoints) {
  Rng rng(11, 0);
  for (int trial = 0; trial < 5; ++trial) {
    MatrixXd points(3, 20);
    for (Eigen::Index i = 0; i < points.size(); ++i) points(i) = rng.Normal();
    const Linkage l = WardLinkage(EuclideanCondensed(points));
    const MatrixXd expected = BruteForceWard(points);
    for (Eigen::Index k = 0; k < 19; ++k) {
      EXPECT_EQ(l.z(k, 0), expected(k, 0)) << "trial " << trial << " row " << k;
      EXPECT_EQ(l.z(k, 1), expected(k, 1)) << "trial " << trial << " row " << k;
      EXPECT_NEAR(l.z(k, 2), expected(k, 2), 1e-10) << "trial " << trial << " row " << k;
      EXPECT_EQ(l.z(k, 3), expected(k, 3)) << "trial " << trial << " row " << k;
    }
  }
}

// Correlation distances (not Euclidean) of 57 random features, like the real input.
Linkage RandomCorrelationLinkage(std::uint64_t seed, Eigen::Index n) {
  Rng rng(seed, 0);
  MatrixXf frames(n, 400);
  for (Eigen::Index f = 0; f < frames.cols(); ++f) {
    const double common = rng.Normal();
    for (Eigen::Index i = 0; i < n; ++i) {
      frames(i, f) = static_cast<float>((i % 3) * common + rng.Normal());
    }
  }
  std::vector<int> rows(static_cast<std::size_t>(n));
  std::iota(rows.begin(), rows.end(), 0);
  return WardLinkage(CorrelationDistance(PearsonCorrelation(frames, rows, Parallelism(1)).r));
}

TEST(WardLinkageTest, HeightsNonDecreasingAndTreeWellFormed) {
  const Eigen::Index n = 57;
  const Linkage l = RandomCorrelationLinkage(12, n);
  std::set<int> used;
  for (Eigen::Index k = 0; k < n - 1; ++k) {
    if (k > 0) {
      EXPECT_GE(l.z(k, 2), l.z(k - 1, 2)) << "row " << k;
    }
    const int a = static_cast<int>(l.z(k, 0)), b = static_cast<int>(l.z(k, 1));
    EXPECT_LT(a, b);
    EXPECT_LT(b, n + k);  // merges only clusters that already exist
    EXPECT_TRUE(used.insert(a).second);
    EXPECT_TRUE(used.insert(b).second);
    const double size_a = a < n ? 1 : l.z(a - n, 3), size_b = b < n ? 1 : l.z(b - n, 3);
    EXPECT_EQ(l.z(k, 3), size_a + size_b);
  }
  EXPECT_EQ(l.z(n - 2, 3), n);
  std::vector<int> order = LeafOrder(l);
  std::sort(order.begin(), order.end());
  std::vector<int> identity(n);
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(order, identity);
}

TEST(WardLinkageTest, CutGivesExpectedClusters) {
  const Linkage l = WardLinkage(Condensed1D({0, 1, 2, 10, 11}));
  EXPECT_EQ(CutAtHeight(l, 0.5), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(CutAtHeight(l, 1.0), (std::vector<int>{0, 0, 1, 2, 2}));  // at most tau
  EXPECT_EQ(CutAtHeight(l, 1.5), (std::vector<int>{0, 0, 1, 2, 2}));
  EXPECT_EQ(CutAtHeight(l, 2.0), (std::vector<int>{0, 0, 0, 1, 1}));
  EXPECT_EQ(CutAtHeight(l, 100.0), (std::vector<int>{0, 0, 0, 0, 0}));
  // Labels follow the smallest member, not the merge order.
  const Linkage m = WardLinkage(Condensed1D({10, 0, 11, 1}));
  EXPECT_EQ(CutAtHeight(m, 2.0), (std::vector<int>{0, 1, 0, 1}));
}

// Cophenetic distance of two leaves: the height of the first merge that joins them.
double Cophenetic(const Linkage& l, int x, int y) {
  const Eigen::Index n = l.leaves;
  std::vector<std::set<int>> members(static_cast<std::size_t>(2 * n - 1));
  for (int i = 0; i < n; ++i) members[i] = {i};
  for (Eigen::Index k = 0; k < n - 1; ++k) {
    auto& merged = members[n + k];
    merged = members[static_cast<int>(l.z(k, 0))];
    merged.insert(members[static_cast<int>(l.z(k, 1))].begin(),
                  members[static_cast<int>(l.z(k, 1))].end());
    if (merged.count(x) && merged.count(y)) return l.z(k, 2);
  }
  return INFINITY;
}

TEST(WardLinkageTest, CutMatchesCopheneticDefinition) {
  const Eigen::Index n = 30;
  const Linkage l = RandomCorrelationLinkage(13, n);
  for (double tau : {0.3, 0.7, 1.0, 1.5}) {
    const std::vector<int> labels = CutAtHeight(l, tau);
    for (int x = 0; x < n; ++x) {
      for (int y = x + 1; y < n; ++y) {
        EXPECT_EQ(labels[x] == labels[y], Cophenetic(l, x, y) <= tau)
            << "tau " << tau << " leaves " << x << "," << y;
      }
    }
  }
}

// Cross-check with SciPy 1.10.1 on a non-Euclidean input, d_ij = 0.05 + |sin(1.7 i + 0.9 j)|:
//   Z = scipy.cluster.hierarchy.linkage(d, method="ward"); leaves_list(Z);
//   fcluster(Z, 0.7, criterion="distance") = [3, 1, 2, 2, 4, 1, 4, 3, 1, 1] (1-based, SciPy's
//   numbering; ours numbers clusters by smallest member).
TEST(WardLinkageTest, MatchesSciPy) {
  const Eigen::Index n = 10;
  VectorXd d(n * (n - 1) / 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      d(CondensedIndex(n, i, j)) = 0.05 + std::abs(std::sin(1.7 * i + 0.9 * j));
    }
  }
  const double scipy_z[9][4] = {{5, 8, 0.057963183785937344, 2},  {0, 7, 0.066813900484349709, 2},
                                {2, 3, 0.23216250427209589, 2},   {4, 6, 0.40822928223682875, 2},
                                {1, 9, 0.41647912925192676, 2},   {10, 14, 0.68712947593448381, 4},
                                {11, 13, 0.90576544549243609, 4}, {12, 16, 1.079439251221354, 6},
                                {15, 17, 1.4895084744511831, 10}};
  const Linkage l = WardLinkage(d);
  for (Eigen::Index k = 0; k < n - 1; ++k) {
    ExpectRow(l, k, scipy_z[k][0], scipy_z[k][1], scipy_z[k][2], scipy_z[k][3]);
  }
  EXPECT_EQ(LeafOrder(l), (std::vector<int>{5, 8, 1, 9, 2, 3, 0, 7, 4, 6}));
  EXPECT_EQ(CutAtHeight(l, 0.7), (std::vector<int>{0, 1, 2, 2, 3, 1, 3, 0, 1, 1}));
  EXPECT_EQ(CutAtHeight(l, 1.2), (std::vector<int>{0, 1, 0, 0, 0, 1, 0, 0, 1, 1}));
}

TEST(WardLinkageTest, RejectsBadInput) {
  EXPECT_THROW(WardLinkage(VectorXd::Zero(4)), InputError);  // not n(n-1)/2
  EXPECT_THROW(WardLinkage(VectorXd::Zero(0)), InputError);  // n < 2
  VectorXd d = Condensed1D({0, 1, 2});
  d(1) = -0.5;
  EXPECT_THROW(WardLinkage(d), InputError);
  d(1) = NAN;
  EXPECT_THROW(WardLinkage(d), InputError);
  const Linkage l = WardLinkage(Condensed1D({0, 1, 2}));
  EXPECT_THROW(CutAtHeight(l, -1.0), InputError);
  EXPECT_THROW(CutAtHeight(l, NAN), InputError);
}

TEST(WardLinkageTest, TwoPoints) {
  VectorXd d(1);
  d << 0.25;
  const Linkage l = WardLinkage(d);
  ExpectRow(l, 0, 0, 1, 0.25, 2);
  EXPECT_EQ(LeafOrder(l), (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace nicobench::features
