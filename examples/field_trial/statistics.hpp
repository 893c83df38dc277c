// The field trial's statistics over the seeds: mean, sample standard deviation and range of one quantity,
// and a least-squares line (Fig. 9's trend per object).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace field_trial {

/// Mean, sample standard deviation and range of one quantity over the seeds.
struct Stats {
  double mean = 0, sd = 0, min = 0, max = 0;
  std::size_t n = 0;
};
inline Stats stats_of(const std::vector<double>& v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  s.min = s.max = v.front();
  for (double x : v) s.mean += x, s.min = std::min(s.min, x), s.max = std::max(s.max, x);
  s.mean /= double(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(s.sd / double(v.size() - 1)) : 0.0;
  return s;
}

/// `f` of every seed's result, in seed order.
template <class Seed, class F>
std::vector<double> per_seed(const std::vector<Seed>& runs, F&& f) {
  std::vector<double> v;
  for (const Seed& r : runs) v.push_back(double(f(r)));
  return v;
}
template <class Seed, class F>
Stats over_seeds(const std::vector<Seed>& runs, F&& f) {
  return stats_of(per_seed(runs, f));
}

/// Least-squares line y = a + b x.
struct LineFit {
  double intercept = 0, slope = 0;
};
inline LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  const double den = n * sxx - sx * sx;
  if (n < 2 || den == 0) return {n ? sy / n : 0, 0};
  const double b = (n * sxy - sx * sy) / den;
  return {(sy - b * sx) / n, b};
}

}  // namespace field_trial
