#include "core/stats/student_t.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nicobench::stats {
namespace {

// Two-sided 95 % critical values t_{0.975, df} from a t-table (e.g. NIST/SEMATECH
// e-Handbook of Statistical Methods, Sec. 1.3.6.7.2), and the normal limit.
TEST(StudentTTest, QuantileMatchesTTable) {
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.706, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 2), 4.303, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 4), 2.776, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 9), 2.262, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 30), 2.042, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.95, 10), 1.812, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.995, 5), 4.032, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e7), 1.959964, 1e-5);
}

// df = 1 is the Cauchy distribution and df = 2 has a closed form: exact cross-checks.
TEST(StudentTTest, CdfMatchesClosedForms) {
  for (double t : {-7.0, -1.5, -0.2, 0.0, 0.3, 1.0, 4.0, 40.0}) {
    EXPECT_NEAR(StudentTCdf(t, 1), 0.5 + std::atan(t) / M_PI, 1e-13) << t;
    EXPECT_NEAR(StudentTCdf(t, 2), 0.5 + t / (2.0 * std::sqrt(2.0 + t * t)), 1e-13) << t;
  }
  EXPECT_NEAR(StudentTQuantile(0.9, 1), std::tan(M_PI * 0.4), 1e-9);
}

TEST(StudentTTest, QuantileInvertsCdfAndIsSymmetric) {
  for (double df : {1.0, 3.0, 4.5, 20.0}) {
    for (double p : {0.01, 0.3, 0.5, 0.8, 0.999}) {
      const double t = StudentTQuantile(p, df);
      EXPECT_NEAR(StudentTCdf(t, df), p, 1e-11) << df << " " << p;
      EXPECT_NEAR(StudentTQuantile(1.0 - p, df), -t, 1e-9 * std::max(1.0, std::fabs(t)));
    }
  }
}

TEST(StudentTTest, IncompleteBetaEdgesAndSymmetry) {
  EXPECT_EQ(RegularizedIncompleteBeta(2.0, 3.0, 0.0), 0.0);
  EXPECT_EQ(RegularizedIncompleteBeta(2.0, 3.0, 1.0), 1.0);
  // I_x(1, 1) = x; I_x(a, b) = 1 - I_{1-x}(b, a).
  EXPECT_NEAR(RegularizedIncompleteBeta(1.0, 1.0, 0.37), 0.37, 1e-14);
  EXPECT_NEAR(RegularizedIncompleteBeta(2.5, 0.5, 0.7),
              1.0 - RegularizedIncompleteBeta(0.5, 2.5, 0.3), 1e-13);
  // I_x(2, 2) = 3 x^2 - 2 x^3.
  EXPECT_NEAR(RegularizedIncompleteBeta(2.0, 2.0, 0.25), 3 * 0.0625 - 2 * 0.015625, 1e-14);
}

}  // namespace
}  // namespace nicobench::stats
