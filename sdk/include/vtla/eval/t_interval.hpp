#pragma once
// Confidence intervals from few repeats (the probe's 5 splits, a handful of seeds): Student's t,
// not the normal 1.96, because with n = 5 the sample standard deviation is itself uncertain and
// t_{0.975, 4} = 2.776 gives the interval its stated coverage. Pure C++.
#include <vector>

#include "vtla/export.hpp"

namespace vtla::eval {

// The p-quantile of Student's t distribution with `df` degrees of freedom (df > 0, 0 < p < 1):
// the t with P(T <= t) = p, e.g. student_t_quantile(0.975, 4) = 2.7764. Computed from the
// regularised incomplete beta function (continued fraction) and bisection, to ~1e-10.
VTLA_API double student_t_quantile(double p, double df);
// P(T <= t) for Student's t with `df` degrees of freedom.
VTLA_API double student_t_cdf(double t, double df);

struct VTLA_API TInterval {
  double mean = 0.0;
  double half_width = 0.0;  // t_{(1+level)/2, n-1} * s / sqrt(n); 0 for n < 2
  double std = 0.0;         // sample standard deviation (n - 1); 0 for n < 2
  int n = 0;
};
// Mean and the two-sided `level` confidence half-width of the mean (level in (0, 1)).
VTLA_API TInterval mean_t_interval(const std::vector<double>& values, double level = 0.95);

}  // namespace vtla::eval
