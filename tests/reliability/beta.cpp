// The Beta CDF and quantile the default reliability model bounds its estimates with, against the binomial
// identity I_x(a, b) = P(Binomial(a + b - 1, x) >= a) for whole a and b, summed term by term.
#include <doctest/doctest.h>

#include <cmath>

#include "feeler/reliability/beta.hpp"

namespace {
double binomial_tail(int a, int b, double x) {  // P(Binomial(a + b - 1, x) >= a)
  const int n = a + b - 1;
  double sum = 0;
  for (int j = a; j <= n; ++j)
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) + j * std::log(x) +
                    (n - j) * std::log1p(-x));
  return sum;
}
}  // namespace

TEST_CASE("beta_cdf matches the binomial tail for whole parameters") {
  for (int a = 1; a <= 60; a += 7)
    for (int b = 1; b <= 40; b += 3)
      for (double x : {0.01, 0.2, 0.5, 0.77, 0.9, 0.97, 0.999}) {
        CAPTURE(a);
        CAPTURE(b);
        CAPTURE(x);
        CHECK(feeler::beta_cdf(x, a, b) == doctest::Approx(binomial_tail(a, b, x)).epsilon(1e-9));
      }
}

TEST_CASE("beta_cdf: closed forms and the ends") {
  // Beta(a, 1): x^a; Beta(1, b): 1 - (1 - x)^b; Beta(0.5, 0.5): (2 / pi) asin(sqrt(x))
  for (double x : {0.05, 0.3, 0.6, 0.95}) {
    CHECK(feeler::beta_cdf(x, 3.5, 1) == doctest::Approx(std::pow(x, 3.5)).epsilon(1e-10));
    CHECK(feeler::beta_cdf(x, 1, 2.25) == doctest::Approx(1 - std::pow(1 - x, 2.25)).epsilon(1e-10));
    CHECK(feeler::beta_cdf(x, 0.5, 0.5) == doctest::Approx(2 / M_PI * std::asin(std::sqrt(x))).epsilon(1e-10));
  }
  CHECK(feeler::beta_cdf(0, 2, 3) == 0);
  CHECK(feeler::beta_cdf(-1, 2, 3) == 0);
  CHECK(feeler::beta_cdf(1, 2, 3) == 1);
  CHECK(feeler::beta_cdf(7, 2, 3) == 1);
}

TEST_CASE("beta_quantile inverts beta_cdf") {
  for (double a : {1.0, 2.5, 14.0, 300.0})
    for (double b : {0.6, 1.0, 3.0, 40.0})
      for (double p : {0.01, 0.1, 0.25, 0.5, 0.9}) {
        const double x = feeler::beta_quantile(p, a, b);
        CHECK(feeler::beta_cdf(x, a, b) == doctest::Approx(p).epsilon(1e-8));
      }
  // Beta(n + 1, 1): the p-quantile is p^(1 / (n + 1))
  CHECK(feeler::beta_quantile(0.25, 14, 1) == doctest::Approx(std::pow(0.25, 1.0 / 14)).epsilon(1e-10));
  CHECK(feeler::beta_quantile(0, 2, 2) == 0);
  CHECK(feeler::beta_quantile(1, 2, 2) == 1);
}

TEST_CASE("bad Beta arguments are refused") {
  CHECK_THROWS_AS(feeler::beta_cdf(0.5, 0, 1), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::beta_cdf(0.5, 1, -2), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::beta_cdf(0.5, INFINITY, 1), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::beta_cdf(NAN, 1, 1), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::beta_quantile(1.5, 1, 1), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::beta_quantile(NAN, 1, 1), feeler::InvalidArgument);
}
