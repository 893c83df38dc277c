// Simulated Kinect depth camera, ray-cast, noisy, organised (paper II sensor).
// 640x480 pinhole with depth-dependent axial noise, disparity quantisation and invalid pixels
// (out of range, depth edges, random blobs). Output: an organised cloud in the camera frame C.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/sim/detail/rng.hpp"
#include "feeler/sim/ray.hpp"
#include "feeler/sim/world.hpp"

namespace feeler::sim {

class DepthCamera {
 public:
  struct Settings {
    int width_px = 640;  ///< Kinect v1 depth resolution
    int height_px = 480;
    double fx_px = 525, fy_px = 525, cx_px = 319.5, cy_px = 239.5;  ///< standard Kinect v1 intrinsics
    double min_range_m = 0.4;                                       ///< Kinect near limit; not in the paper
    double max_range_m = 4.0;                                       ///< no return beyond this; not in the paper
    /// Axial noise sigma(z) = base + quadratic * (z - offset)^2 (Nguyen et al. 2012 Kinect model;
    /// the paper only says "considerable noise").
    double noise_base_m = 0.0012;
    double noise_quadratic_per_m = 0.0019;
    double noise_offset_m = 0.4;
    /// Depth comes from disparity d = fx * baseline / z, quantised in steps of disparity_step_px,
    /// so the depth step grows with z^2 (Kinect v1: 7.5 cm baseline, 1/8 px sub-pixel steps).
    double baseline_m = 0.075;
    double disparity_step_px = 0.125;
    /// A pixel whose 4-neighbour is nearer by more than edge_jump_ratio * z lies on the far side of
    /// a depth edge (where the Kinect's projector is shadowed) and is dropped with this probability.
    double edge_jump_ratio = 0.05;
    double edge_drop_probability = 0.6;
    /// Random invalid discs ("blobs": specular or absorbing patches) covering about this fraction.
    double blob_fraction = 0.02;
    double blob_radius_min_px = 3;
    double blob_radius_max_px = 10;
  };

  DepthCamera() : DepthCamera(Settings{}) {}
  explicit DepthCamera(const Settings& s) : s_(s) {
    const char* where = "sim::DepthCamera::Settings";
    FEELER_CHECK(s.width_px > 0 && s.height_px > 0, where, "width_px and height_px must be positive");
    FEELER_CHECK(s.fx_px > 0 && s.fy_px > 0 && std::isfinite(s.cx_px) && std::isfinite(s.cy_px), where,
                 "fx_px, fy_px must be positive and cx_px, cy_px finite");
    FEELER_CHECK(s.min_range_m > 0 && s.min_range_m < s.max_range_m && std::isfinite(s.max_range_m), where,
                 "need 0 < min_range_m < max_range_m, finite");
    FEELER_CHECK(s.noise_base_m >= 0 && s.noise_quadratic_per_m >= 0 && std::isfinite(s.noise_offset_m), where,
                 "noise_base_m and noise_quadratic_per_m must be >= 0");
    FEELER_CHECK(s.baseline_m > 0 && s.disparity_step_px >= 0, where,
                 "baseline_m must be positive and disparity_step_px >= 0 (0: no quantisation)");
    FEELER_CHECK(s.edge_jump_ratio > 0 && s.edge_drop_probability >= 0 && s.edge_drop_probability <= 1, where,
                 "edge_jump_ratio must be positive and edge_drop_probability in [0, 1]");
    FEELER_CHECK(s.blob_fraction >= 0 && s.blob_fraction < 1 && s.blob_radius_min_px > 0 &&
                     s.blob_radius_min_px <= s.blob_radius_max_px,
                 where, "need blob_fraction in [0, 1) and 0 < blob_radius_min_px <= blob_radius_max_px");
    x_per_z_.resize(static_cast<std::size_t>(s.width_px));
    y_per_z_.resize(static_cast<std::size_t>(s.height_px));
    for (int u = 0; u < s.width_px; ++u) x_per_z_[static_cast<std::size_t>(u)] = (u - s.cx_px) / s.fx_px;
    for (int v = 0; v < s.height_px; ++v) y_per_z_[static_cast<std::size_t>(v)] = (v - s.cy_px) / s.fy_px;
  }

  const Settings& settings() const { return s_; }
  std::size_t pixel_count() const { return x_per_z_.size() * y_per_z_.size(); }

  /// Axial noise standard deviation at depth z.
  double noise_sigma_m(double z_m) const {
    const double d = z_m - s_.noise_offset_m;
    return s_.noise_base_m + s_.noise_quadratic_per_m * d * d;
  }

  /// Noise-free depth (z in C) per pixel, row-major; +infinity where no surface is hit.
  /// `extra` bodies (e.g. the antenna tip) are drawn as if part of the world.
  std::vector<double> render_ideal_depth(const World& world, const Eigen::Isometry3d& T_world_camera,
                                         std::span<const Body> extra = {}) const {
    FEELER_CHECK(T_world_camera.matrix().allFinite(), "sim::DepthCamera::render", "T_world_camera must be finite");
    std::vector<double> depth(pixel_count(), std::numeric_limits<double>::infinity());
    const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
    for (const auto& b : world.bodies) draw(transformed(b.shape, T_camera_world), depth);
    for (const auto& b : extra) draw(transformed(b.shape, T_camera_world), depth);
    return depth;
  }

  /// One frame: organised row-major cloud (index v * width + u) in C, NaN where invalid.
  /// The same world, pose and seed give the same frame.
  Cloud<float> render(const World& world, const Eigen::Isometry3d& T_world_camera, std::uint64_t seed,
                      std::span<const Body> extra = {}) const {
    const std::vector<double> ideal = render_ideal_depth(world, T_world_camera, extra);
    return sense(ideal, seed);
  }

  /// The sensor model alone: noise, quantisation and invalid pixels applied to an ideal depth image.
  Cloud<float> sense(const std::vector<double>& ideal, std::uint64_t seed) const {
    FEELER_CHECK(ideal.size() == pixel_count(), "sim::DepthCamera::sense", "depth image size must be width * height");
    const int W = s_.width_px, H = s_.height_px;
    std::vector<unsigned char> invalid(ideal.size(), 0);
    mark_edges(ideal, invalid, detail::Rng::derived(seed, 1));
    mark_blobs(invalid, detail::Rng::derived(seed, 2));
    detail::Rng noise = detail::Rng::derived(seed, 3);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    Cloud<float> cloud(ideal.size(), Point3<float>::Constant(nan));
    const double fb = s_.fx_px * s_.baseline_m;
    for (int v = 0; v < H; ++v) {
      for (int u = 0; u < W; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(W) + static_cast<std::size_t>(u);
        double z = ideal[i];
        if (invalid[i] || !(z >= s_.min_range_m && z <= s_.max_range_m)) continue;
        z += noise_sigma_m(z) * noise.normal();
        if (s_.disparity_step_px > 0) {
          const double disparity = std::round(fb / z / s_.disparity_step_px) * s_.disparity_step_px;
          z = fb / disparity;
        }
        if (!(z >= s_.min_range_m && z <= s_.max_range_m)) continue;
        cloud[i] = Point3<float>(static_cast<float>(x_per_z_[static_cast<std::size_t>(u)] * z),
                                 static_cast<float>(y_per_z_[static_cast<std::size_t>(v)] * z), static_cast<float>(z));
      }
    }
    return cloud;
  }

 private:
  static constexpr double kNearClip_m = 1e-4;       // rays start just off the optical centre
  static constexpr double kCylinderPiece_m = 0.08;  // screen-box granularity for long cylinders

  // A long thin cylinder, tilted, has a wide screen box mostly empty: draw it as collinear pieces
  // (their union is the same solid, so the nearest crossing is unchanged) with tight boxes each.
  void draw(const Shape& shape, std::vector<double>& depth) const {
    if (const auto* c = std::get_if<Cylinder>(&shape)) {
      const double piece_m = std::max(kCylinderPiece_m, 4 * c->radius_m);
      const int pieces = std::clamp(static_cast<int>(std::ceil(2 * c->half_length_m / piece_m)), 1, 32);
      if (pieces > 1) {
        const double h = c->half_length_m / pieces;
        for (int k = 0; k < pieces; ++k) {
          const double offset = -c->half_length_m + (2 * k + 1) * h;
          draw_piece(Cylinder{c->center + offset * c->axis, c->axis, c->radius_m, h}, depth);
        }
        return;
      }
    }
    draw_piece(shape, depth);
  }

  // Casts only the pixels inside the shape's projected bounds: thin stems cover a few columns, so a
  // vegetation frame costs about as much as its visible area, not pixels x primitives.
  void draw_piece(const Shape& shape, std::vector<double>& depth) const {
    int u0 = 0, u1 = s_.width_px - 1, v0 = 0, v1 = s_.height_px - 1;
    const Aabb box = bounds(shape);
    if (box.bounded) {
      if (box.max.z() <= kNearClip_m) return;  // wholly behind the camera
      if (box.min.z() > kNearClip_m) {
        double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
        for (int c = 0; c < 8; ++c) {
          const Eigen::Vector3d p((c & 1) ? box.max.x() : box.min.x(), (c & 2) ? box.max.y() : box.min.y(),
                                  (c & 4) ? box.max.z() : box.min.z());
          const double u = s_.fx_px * p.x() / p.z() + s_.cx_px, v = s_.fy_px * p.y() / p.z() + s_.cy_px;
          umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v), vmax = std::max(vmax, v);
        }
        if (umax < 0 || vmax < 0 || umin > s_.width_px - 1 || vmin > s_.height_px - 1) return;
        u0 = std::max(0, static_cast<int>(std::floor(umin)));
        u1 = std::min(s_.width_px - 1, static_cast<int>(std::ceil(umax)));
        v0 = std::max(0, static_cast<int>(std::floor(vmin)));
        v1 = std::min(s_.height_px - 1, static_cast<int>(std::ceil(vmax)));
      }
    }
    std::visit(
        [&](const auto& s) {
          Ray ray;
          for (int v = v0; v <= v1; ++v) {
            double* row = depth.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(s_.width_px);
            for (int u = u0; u <= u1; ++u) {
              ray.direction = {x_per_z_[static_cast<std::size_t>(u)], y_per_z_[static_cast<std::size_t>(v)], 1.0};
              const auto t = intersect(ray, s, kNearClip_m);  // direction.z == 1: t is the depth
              if (t && *t < row[u]) row[u] = *t;
            }
          }
        },
        shape);
  }

  void mark_edges(const std::vector<double>& z, std::vector<unsigned char>& invalid, detail::Rng rng) const {
    const int W = s_.width_px, H = s_.height_px;
    auto at = [&](int u, int v) {
      return z[static_cast<std::size_t>(v) * static_cast<std::size_t>(W) + static_cast<std::size_t>(u)];
    };
    for (int v = 0; v < H; ++v) {
      for (int u = 0; u < W; ++u) {
        const double zi = at(u, v);
        if (!std::isfinite(zi)) continue;
        const double jump = s_.edge_jump_ratio * zi;
        const bool far_side = (u > 0 && zi - at(u - 1, v) > jump) || (u + 1 < W && zi - at(u + 1, v) > jump) ||
                              (v > 0 && zi - at(u, v - 1) > jump) || (v + 1 < H && zi - at(u, v + 1) > jump);
        if (far_side && rng.chance(s_.edge_drop_probability)) {
          invalid[static_cast<std::size_t>(v) * static_cast<std::size_t>(W) + static_cast<std::size_t>(u)] = 1;
        }
      }
    }
  }

  void mark_blobs(std::vector<unsigned char>& invalid, detail::Rng rng) const {
    if (s_.blob_fraction <= 0) return;
    const int W = s_.width_px, H = s_.height_px;
    const double a = s_.blob_radius_min_px, b = s_.blob_radius_max_px;
    const double mean_area = std::numbers::pi * (a * a + a * b + b * b) / 3.0;  // E[pi r^2], r ~ U(a, b)
    const int blobs = static_cast<int>(std::lround(s_.blob_fraction * W * H / mean_area));
    for (int k = 0; k < blobs; ++k) {
      const double cu = rng.uniform(0, W), cv = rng.uniform(0, H), r = rng.uniform(a, b);
      for (int v = std::max(0, static_cast<int>(cv - r)); v <= std::min(H - 1, static_cast<int>(cv + r)); ++v) {
        for (int u = std::max(0, static_cast<int>(cu - r)); u <= std::min(W - 1, static_cast<int>(cu + r)); ++u) {
          if ((u - cu) * (u - cu) + (v - cv) * (v - cv) <= r * r) {
            invalid[static_cast<std::size_t>(v) * static_cast<std::size_t>(W) + static_cast<std::size_t>(u)] = 1;
          }
        }
      }
    }
  }

  Settings s_;
  std::vector<double> x_per_z_, y_per_z_;
};

}  // namespace feeler::sim
