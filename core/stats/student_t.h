// Student's t distribution: the cumulative distribution function and its inverse, for
// confidence intervals of a mean over a handful of seeds. The CDF goes through the
// regularised incomplete beta function, I_x(a, b), evaluated with its continued fraction
// (modified Lentz; Press et al., Numerical Recipes, 3rd ed., Sec. 6.4); the quantile
// inverts the CDF by bisection, which is slow but cannot fail to converge.
#pragma once

namespace nicobench::stats {

// The regularised incomplete beta function I_x(a, b).
// @pre a > 0, b > 0, 0 <= x <= 1 (NB_DEMAND).
double RegularizedIncompleteBeta(double a, double b, double x);

// P(T <= t) for T ~ t(df). @pre df > 0.
double StudentTCdf(double t, double df);

// The t with P(T <= t) = p for T ~ t(df), within 1e-12 relative.
// @pre 0 < p < 1, df > 0.
double StudentTQuantile(double p, double df);

}  // namespace nicobench::stats
