// The antenna tip as the calibration benchmarks see it (paper II.B): a 2 cm sphere's camera-facing
// cap with Kinect noise, alone or among uniform clutter. Shared by bench_calibration and
// bench_calibration_pcl so both time the same points.
#pragma once

#include <cstdint>
#include <utility>

#include <feeler/cloud/traits.hpp>
#include <feeler/core/random.hpp>

namespace feeler::bench {

/// A 2 cm tip at 0.6 m seen from the origin: its camera-facing cap, Kinect-noisy (~290 points
/// at 640x480), appended to a frame as the antenna would add it.
inline Cloud<float> tip_points(SplitMix64& rng, const Eigen::Vector3d& c, double r, std::size_t n) {
  Cloud<float> out;
  while (out.size() < n) {
    // Every draw into a local (here and below): the order of a call's arguments is unspecified.
    const double uz = rng.normal(), uy = rng.normal(), ux = rng.normal();
    const Eigen::Vector3d u = Eigen::Vector3d(ux, uy, uz).normalized();
    const Eigen::Vector3d p = c + r * u;
    if (u.dot(p) >= 0) continue;
    const double sigma = 0.0012 + 0.0019 * (p.z() - 0.4) * (p.z() - 0.4);
    out.push_back((p * (1 + sigma * rng.normal() / p.z())).cast<float>());
  }
  return out;
}

inline const Eigen::Vector3d kTip(0.05, -0.04, 0.85);
inline constexpr double kTipRadius = 0.02;

/// ~1,000 points: 700 on a 2 cm tip's visible cap at kTip (Kinect noise), 300 uniform in a 20 cm
/// cube around it, shuffled. Each seed draws other noise and other clutter; seed 5 is the cloud
/// the single-cloud benchmarks time.
inline Cloud<float> tip_cloud(std::uint64_t seed) {
  SplitMix64 rng{seed};
  Cloud<float> out = tip_points(rng, kTip, kTipRadius, 700);
  for (int i = 0; i < 300; ++i) {
    const double z = 2 * rng.uniform() - 1, y = 2 * rng.uniform() - 1, x = 2 * rng.uniform() - 1;
    out.push_back((kTip + 0.1 * Eigen::Vector3d(x, y, z)).cast<float>());
  }
  for (std::size_t i = out.size(); i > 1; --i) std::swap(out[i - 1], out[rng.next() % i]);
  return out;
}

inline const Cloud<float>& tip_cloud() {
  static const Cloud<float> c = tip_cloud(5);
  return c;
}

}  // namespace feeler::bench
