// The Beta distribution's CDF (the regularized incomplete beta function) and its quantile: what the default
// reliability model needs for a lower credible bound of a success rate.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "feeler/core/check.hpp"

namespace feeler {

namespace detail {
/// Continued fraction of I_x(a, b) (modified Lentz), converging fast for x < (a + 1) / (a + b + 2).
inline double beta_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::abs(d) < tiny) d = tiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 1000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1) < 1e-15) break;
  }
  return h;
}
}  // namespace detail

/// P(X <= x) for X ~ Beta(a, b), a, b > 0 and finite; x outside [0, 1] is clamped.
inline double beta_cdf(double x, double a, double b) {
  FEELER_CHECK(std::isfinite(a) && std::isfinite(b) && a > 0 && b > 0, "beta_cdf", "a and b must be finite and > 0");
  FEELER_CHECK(!std::isnan(x), "beta_cdf", "x must not be NaN");
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1) / (a + b + 2)) return std::clamp(front * detail::beta_fraction(a, b, x) / a, 0.0, 1.0);
  return std::clamp(1 - front * detail::beta_fraction(b, a, 1 - x) / b, 0.0, 1.0);
}

/// The p-quantile of Beta(a, b): the x with P(X <= x) = p, p in [0, 1]. Newton steps on the CDF inside a
/// bracket that every step narrows (a bisection where a step would leave it), to 1e-12: deterministic, so
/// the same inputs give the same bits everywhere.
inline double beta_quantile(double p, double a, double b) {
  FEELER_CHECK(p >= 0 && p <= 1, "beta_quantile", "p must be in [0, 1]");
  FEELER_CHECK(std::isfinite(a) && std::isfinite(b) && a > 0 && b > 0, "beta_quantile",
               "a and b must be finite and > 0");
  if (p == 0) return 0;
  if (p == 1) return 1;
  const double log_norm = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  double lo = 0, hi = 1, x = a / (a + b);
  for (int i = 0; i < 100; ++i) {
    const double f = beta_cdf(x, a, b) - p;
    if (f == 0) return x;
    (f < 0 ? lo : hi) = x;
    const double density = std::exp(log_norm + (a - 1) * std::log(x) + (b - 1) * std::log1p(-x));
    double next = x - f / density;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // also when the density under- or overflows
    if (std::abs(next - x) < 1e-12 || hi - lo < 1e-12) return next;
    x = next;
  }
  return x;
}

}  // namespace feeler
