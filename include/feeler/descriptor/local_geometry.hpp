// A descriptor for real, sparse, noisy and partial views: histograms of local eigenvalue features at
// several radii, the object's extent and shape, its height profile above the ground, how deep its points
// spread behind its front and step between neighbours (vegetation is porous; walls, rocks and car bodies are
// one layer), and which way its surface faces.
// docs/decisions.md "Descriptors for real views" and docs/descriptors.md (on real LiDAR segments) say how the
// defaults were chosen.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "feeler/cloud/cell_order.hpp"
#include "feeler/cloud/disc_grid.hpp"
#include "feeler/cloud/radius_grid.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/cloud/voxel_grid.hpp"
#include "feeler/core/check.hpp"
#include "feeler/core/execution.hpp"
#include "feeler/core/order_statistic.hpp"
#include "feeler/descriptor/descriptor.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"
#include "feeler/descriptor/detail/binning.hpp"
#include "feeler/descriptor/front_view.hpp"
#include "feeler/descriptor/local_shape.hpp"

namespace feeler {

class LocalGeometry {
 public:
  /// describe takes the agent's execution policy (descriptor/descriptor.hpp, Descriptor).
  static constexpr bool takes_execution = true;
  struct Settings {
    /// Neighbourhood radii of the eigenvalue features (not in the paper: several radii beat one, Weinmann et al.
    /// 2015; the larger one still holds neighbours across the rings of a LiDAR at 10-20 m).
    std::vector<float> radii_m{0.1f, 0.3f};
    /// Features at radius r are computed on the centroids of voxels r x leaf_fraction wide (about r / 3), so
    /// cost and histograms do not depend on how densely a sensor samples. 0: every point, exactly.
    float leaf_fraction = 1.0f / 3.0f;
    std::size_t min_neighbors = 5;   ///< fewer (the point itself included): counted as sparse, not described
    std::size_t histogram_bins = 4;  ///< per feature, over [0, 1]
    /// Height bands above the ground for the occupancy profile, metres, ascending; the last is open above.
    std::vector<float> height_bands_m{0.0f, 0.1f, 0.25f, 0.5f, 1.0f};
    /// Depth spread: around every point (on a leaf_m grid), the depths of the points within `roughness_window_m`
    /// across the view are fitted by a plane (a line where they lie on one scan line); the residual is the
    /// point's roughness. A surface, even curved or oblique, has the sensor's noise; foliage lets the sensor see
    /// behind its front, tens of centimetres. Points rougher than `rough_m` are counted.
    float roughness_window_m = 0.15f;
    float roughness_band_m = 0.04f;
    float roughness_leaf_m = 0.05f;
    float rough_m = 0.04f;
    /// The part of the object a robot drives into: points above `window_height_m` or farther than
    /// `window_half_width_m` across the view from the object's centre are not described, so a wall, a car or a
    /// tree reads the same to a Kinect that sees a metre of it and a LiDAR that sees all of it.
    float window_height_m = 1.0f;
    float window_half_width_m = 0.75f;
    /// Porosity in the front view (front_view.hpp), on voxel centroids porosity_radius_m x porosity_leaf_fraction
    /// wide (2.5 cm by default: a dense camera comes down to a LiDAR's density, and a neighbourhood holds about 110
    /// cells whatever the radius, so the cost does not grow with it; 0: every point): each point's roughness and
    /// step among the points within `porosity_radius_m` across and in height; the median and 90th percentile of
    /// both, and the share of steps above `porosity_step_m`. (No share of rough points: a disc this wide covers
    /// most of a small object, so every point's roughness is nearly one number and a share above a threshold
    /// flips between 0 and 1 from one approach to the next.)
    float porosity_radius_m = 0.15f;
    float porosity_leaf_fraction = 1.0f / 6.0f;
    float porosity_step_m = 0.1f;
    /// The ridge of every depth-plane fit, local and global (DepthPlaneSums): slopes are fitted as if the points
    /// also spread this much in every direction, so one scan line does not fit a steep plane.
    float plane_min_spread_m = 0.02f;
    /// Default block weights of a weighted metric, per group of blocks (a group's blocks share its weight).
    /// The first seven were chosen on simulated development data: the extent and the local shape at the
    /// smallest radius carry most; the larger radii add a little. Porosity and orientation, and the porosity
    /// radius, were chosen among fixed candidates on real LiDAR segments by leaving one site out
    /// (docs/descriptors.md; `feeler_evaluate --choose-by-site`).
    struct Weights {
      std::vector<float> radii{1.0f, 0.25f};  ///< the five feature histograms of each radius (the last repeats)
      float sparse = 0.5f;                    ///< the sparse shares of all radii
      float extent = 3.0f;
      float shape_ratios = 0.25f;
      float height_profile = 1.0f;
      float depth_spread = 0.5f;
      float porosity = 4.0f;     ///< front_roughness, front_step and front_step_share, a third each
      float orientation = 3.0f;  ///< facing and thickness, half each
    } weights{};
  };

  /// The descriptor and what went into it.
  struct Result {
    std::vector<float> values;
    std::size_t points = 0;            ///< finite input points within kMaxCoordinateM
    std::vector<std::size_t> queries;  ///< per radius: neighbourhoods described (voxel centroids)
    std::vector<std::size_t> sparse;   ///< per radius: of those, too sparse to describe
  };

  LocalGeometry() : LocalGeometry(Settings{}) {}
  explicit LocalGeometry(const Settings& s) : s_(s) {
    const char* where = "LocalGeometry::Settings";
    FEELER_CHECK(!s.radii_m.empty() && s.radii_m.size() <= 8, where, "give 1 to 8 radii");
    for (float r : s.radii_m) FEELER_CHECK(std::isfinite(r) && r > 0 && r < 100, where, "radii_m must be in (0, 100)");
    FEELER_CHECK(std::isfinite(s.leaf_fraction) && s.leaf_fraction >= 0 && s.leaf_fraction <= 1, where,
                 "leaf_fraction must be in [0, 1]");
    FEELER_CHECK(s.min_neighbors >= 3 && s.min_neighbors <= 10000, where, "min_neighbors must be in [3, 10000]");
    FEELER_CHECK(s.histogram_bins >= 1 && s.histogram_bins <= 64, where, "histogram_bins must be in [1, 64]");
    const auto& w = s.weights;
    FEELER_CHECK(!w.radii.empty(), where, "weights.radii needs at least one weight");
    for (float v : w.radii) FEELER_CHECK(std::isfinite(v) && v >= 0, where, "weights must be finite and >= 0");
    for (float v : {w.sparse, w.extent, w.shape_ratios, w.height_profile, w.depth_spread, w.porosity, w.orientation})
      FEELER_CHECK(std::isfinite(v) && v >= 0, where, "weights must be finite and >= 0");
    FEELER_CHECK(
        !s.height_bands_m.empty() && s.height_bands_m.size() <= 32 &&
            std::is_sorted(s.height_bands_m.begin(), s.height_bands_m.end()) &&
            std::all_of(s.height_bands_m.begin(), s.height_bands_m.end(), [](float h) { return std::isfinite(h); }),
        where, "height_bands_m must be 1 to 32 finite ascending heights");
    for (float v : {s.roughness_window_m, s.roughness_band_m, s.roughness_leaf_m, s.rough_m, s.window_height_m,
                    s.window_half_width_m})
      FEELER_CHECK(
          std::isfinite(v) && v > 0, where,
          "roughness_window_m, roughness_leaf_m, rough_m, window_height_m and window_half_width_m must be > 0");
    for (float v : {s.porosity_radius_m, s.porosity_step_m})
      FEELER_CHECK(std::isfinite(v) && v > 0 && v < 100, where,
                   "porosity_radius_m and porosity_step_m must be in (0, 100)");
    FEELER_CHECK(
        std::isfinite(s.porosity_leaf_fraction) && s.porosity_leaf_fraction >= 0 && s.porosity_leaf_fraction <= 1,
        where, "porosity_leaf_fraction must be in [0, 1] (0: every point)");
    FEELER_CHECK(std::isfinite(s.plane_min_spread_m) && s.plane_min_spread_m >= 0 && s.plane_min_spread_m < 100, where,
                 "plane_min_spread_m must be in [0, 100)");
    layout_ = make_layout();
  }

  const Settings& settings() const { return s_; }
  const DescriptorLayout& layout() const { return layout_; }

  /// `exec` runs the neighbourhoods (core/execution.hpp): the values are the same for every policy.
  template <PointCloud C, ExecutionPolicy E = Sequential>
  void describe(const C& cloud, std::span<float> out, const E& exec = {}) const {
    detail::check_output(out, layout_.dimension, "LocalGeometry::describe");
    const Result r = compute(cloud, exec);
    std::copy(r.values.begin(), r.values.end(), out.begin());
  }

  /// Points with a coordinate beyond this are dropped like non-finite ones: no sensor sees them, and their
  /// extents and squares would give values no memory takes (above 1e15).
  static constexpr double kMaxCoordinateM = 1e6;

  /// Neighbourhoods per chunk of exec's loop: each query's feature bins and each point's roughness go to its
  /// own slot, and the histograms and lists are made from the slots in order afterwards.
  static constexpr std::size_t kQueriesPerChunk = 64;

  /// No finite point: all zeros. Points in the levelled ground frame (Descriptor concept).
  template <PointCloud C, ExecutionPolicy E = Sequential>
  Result compute(const C& cloud, const E& exec = {}) const {
    Result r;
    r.values.assign(layout_.dimension, 0.0f);
    // The caller's own buffers, kept from call to call: memory a worker wrote last, which a new vector may well
    // be, costs a transfer from that worker's cache for every line written (measured: twice the time here).
    // A call nested in this one on the same thread (a policy that runs other work while it waits) takes a
    // vector of its own.
    thread_local Cloud<float> points_buffer;
    thread_local bool buffer_taken = false;
    Cloud<float> nested;
    const bool mine = !buffer_taken;
    Cloud<float>& points = mine ? points_buffer : nested;  // a reference: the tasks capture it, not their thread's
    buffer_taken = true;
    const struct Release {
      bool mine;
      ~Release() {
        if (mine) buffer_taken = false;
      }
    } release{mine};
    points.clear();
    points.reserve(feeler::size(cloud));
    for (std::size_t i = 0; i < feeler::size(cloud); ++i) {
      const auto p = feeler::point(cloud, i);
      if (detail::finite3(p) && p.cwiseAbs().maxCoeff() <= kMaxCoordinateM)
        points.push_back(Point3<float>(p.template cast<float>()));
    }
    r.points = points.size();
    window(points);
    // Cell by cell at the coarsest voxel leaf: the voxel grids below keep a small cache of recent voxels, which
    // points in random order (a merged scan, a simulator's samples) would miss at almost every point. The order
    // moves sums by roundings only; the values measured the same, bit for bit, on the benchmark's shrubs and 396
    // real segments (not a guarantee).
    thread_local Cloud<float> order_scratch;
    order_by_cell(points, coarsest_leaf(), order_scratch);
    if (points.empty()) {
      r.queries.assign(s_.radii_m.size(), 0);
      r.sparse.assign(s_.radii_m.size(), 0);
      return r;
    }
    float* out = r.values.data();
    // The height profile counts voxels of the smallest radius's leaf: the same cloud as that radius's queries.
    const float r_min = *std::min_element(s_.radii_m.begin(), s_.radii_m.end());
    const float profile_leaf = r_min * std::max(s_.leaf_fraction, 1.0f / 3.0f);
    const std::size_t radii = s_.radii_m.size();
    std::size_t profile_radius = radii;  // the first radius whose queries are the profile's voxels, if any
    for (std::size_t k = 0; k < radii && profile_radius == radii; ++k)
      if (s_.radii_m[k] * s_.leaf_fraction == profile_leaf) profile_radius = k;

    // What every part searches or summarises is built first, each piece its own task, side by side: the radii's
    // queries and grids, the roughness's and the front view's voxels, the object's shape, the profile's voxels.
    // The pieces are independent and each goes to its own slot, so which worker builds which changes nothing.
    const View view = view_of(points);
    std::vector<Cloud<float>> queries(radii);
    std::vector<std::optional<RadiusGrid<float>>> grids(radii);
    Roughness fine;
    std::vector<ViewPoint> front;
    Shape shape;
    Facing facing;
    Cloud<float> profile_voxels;
    const std::size_t tasks = radii + 4;
    std::atomic<std::size_t> next{0};
    const auto run_tasks = [&] {
      // Roughly costliest first, claimed as the workers come free.
      for (std::size_t t; (t = next.fetch_add(1, std::memory_order_relaxed)) < tasks;) {
        if (t == 0) {
          shape = shape_of(points, view);
        } else if (t == 1) {
          for (const auto& p : downsampled(points, s_.porosity_radius_m * s_.porosity_leaf_fraction))
            front.push_back(view.front(p));
          facing = facing_of(front);
        } else if (t == 2) {
          fine = roughness_points(points, view);
        } else if (t == 3) {
          if (profile_radius == radii) profile_voxels = downsampled(points, profile_leaf);
        } else {
          const std::size_t k = t - 4;
          queries[k] = downsampled(points, s_.radii_m[k] * s_.leaf_fraction);
          grids[k].emplace(queries[k], s_.radii_m[k]);
        }
      }
    };
    const std::size_t workers = std::clamp<std::size_t>(exec.workers(), 1, tasks);
    exec.for_each_chunk(workers, 1, [&](std::size_t, std::size_t, std::size_t) { run_tasks(); });
    run_tasks();  // none left unless a policy skipped a chunk: then the caller builds the rest

    for (std::size_t k = 0; k < radii; ++k) {
      const Cloud<float>& q = queries[k];
      const RadiusGrid<float>& grid = *grids[k];
      constexpr std::uint8_t kSparse = 0xFF;  // histogram_bins <= 64
      std::vector<std::uint8_t> bins(5 * q.size());
      exec.for_each_chunk(q.size(), kQueriesPerChunk, [&](std::size_t b, std::size_t e, std::size_t) {
        for (std::size_t i = b; i < e; ++i) {
          NeighborhoodSums sums(q[i].cast<double>());
          grid.for_each_within(q[i], [&](std::uint32_t j, float) { sums.add(q[j].cast<double>()); });
          const LocalShape local = sums.shape(s_.min_neighbors);
          const float f[5] = {local.linearity, local.surfaceness, local.scatter, local.normal_verticality,
                              local.principal_verticality};
          for (std::size_t m = 0; m < 5; ++m)
            bins[5 * i + m] = local.valid ? static_cast<std::uint8_t>(bin(f[m])) : kSparse;
        }
      });
      std::size_t sparse = 0;
      std::vector<float> hist(5 * s_.histogram_bins, 0.0f);
      for (std::size_t i = 0; i < q.size(); ++i) {
        if (bins[5 * i] == kSparse) {
          ++sparse;
          continue;
        }
        for (std::size_t m = 0; m < 5; ++m) ++hist[m * s_.histogram_bins + bins[5 * i + m]];
      }
      const std::size_t described = q.size() - sparse;
      for (std::size_t m = 0; m < hist.size(); ++m) out[m] = described ? hist[m] / static_cast<float>(described) : 0.0f;
      out += hist.size();
      *out++ = share(sparse, q.size());  // no queries when every voxel key overflows (a tiny leaf)
      r.queries.push_back(q.size());
      r.sparse.push_back(sparse);
    }
    write_global(view, shape, profile_radius < radii ? queries[profile_radius] : profile_voxels, fine, front, facing,
                 out, exec);
    return r;
  }

 private:
  static constexpr const char* kFeatures[5] = {"linearity", "surfaceness", "scatter", "normal_verticality",
                                               "principal_verticality"};

  std::size_t bin(float v) const {
    const auto b = static_cast<std::size_t>(std::clamp(v, 0.0f, 1.0f) * static_cast<float>(s_.histogram_bins));
    return std::min(b, s_.histogram_bins - 1);
  }

  // The widest voxel leaf the descriptor downsamples with: the radii's, the profile's (see compute), the
  // roughness's and the front view's. A leaf of 0 (every point) is left out; the roughness's is never 0.
  float coarsest_leaf() const {
    const float r_min = *std::min_element(s_.radii_m.begin(), s_.radii_m.end());
    float leaf = std::max({s_.roughness_leaf_m, s_.porosity_radius_m * s_.porosity_leaf_fraction,
                           r_min * std::max(s_.leaf_fraction, 1.0f / 3.0f)});
    for (float r : s_.radii_m) leaf = std::max(leaf, r * s_.leaf_fraction);
    return leaf;
  }

  // Voxel centroids at `leaf_m`. The grids live per thread and per leaf size, so their tables are reused from
  // object to object (describe stays const and reentrant; a new grid's table would cost more than a small
  // object's whole pass).
  static Cloud<float> downsampled(const Cloud<float>& points, float leaf_m) {
    if (leaf_m <= 0) return points;
    thread_local std::vector<std::pair<float, VoxelGrid<float>>> grids;
    auto it = std::find_if(grids.begin(), grids.end(), [&](const auto& g) { return g.first == leaf_m; });
    if (it == grids.end()) {
      if (grids.size() >= 16) grids.clear();  // many settings in one thread: start over rather than grow
      grids.emplace_back(leaf_m, VoxelGrid<float>({.leaf_size_m = leaf_m}));
      it = grids.end() - 1;
    }
    thread_local VoxelResult<float> result;
    it->second.downsample_into(points, Everywhere{}, result);
    return result.centroids;
  }

  // The view runs from the sensor (the frame's origin, horizontally) to the object's centroid.
  struct View {
    Eigen::Vector2d dir{0, 1};  // horizontal unit vector along the view (x, z)
    double across(const Point3<float>& p) const { return dir.y() * p.x() - dir.x() * p.z(); }
    double along(const Point3<float>& p) const { return dir.x() * p.x() + dir.y() * p.z(); }
    ViewPoint front(const Point3<float>& p) const { return {across(p), -static_cast<double>(p.y()), along(p)}; }
  };
  static View view_of(const Cloud<float>& points) {
    double x = 0, z = 0;
    for (const auto& p : points) x += p.x(), z += p.z();
    View v;
    const double n = std::hypot(x, z);
    if (n > 1e-9) v.dir = {x / n, z / n};
    return v;
  }

  // Keeps the points in the window: up to window_height_m, and within window_half_width_m across the view of the
  // median across position.
  void window(Cloud<float>& points) const {
    if (points.empty()) return;
    const View v = view_of(points);
    thread_local std::vector<double> across, scratch;  // (see compute)
    across.clear();
    for (const auto& p : points) across.push_back(v.across(p));
    const double centre = kth_smallest(across, across.size() / 2, scratch);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (!(-points[i].y() > s_.window_height_m || std::abs(across[i] - centre) > s_.window_half_width_m))
        points[kept++] = points[i];
    points.resize(kept);
  }

  // The object's extent along and across the view and in height, its shape ratios and its covariance's axes.
  struct Shape {
    double width = 0, depth = 0, top = 0;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes;
  };
  static Shape shape_of(const Cloud<float>& points, const View& view) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : points) mean += p.cast<double>();
    mean /= static_cast<double>(points.size());
    double w0 = 1e300, w1 = -1e300, d0 = 1e300, d1 = -1e300, top = 0;
    // The covariance's six distinct sums as scalars: the same products, added in the same order, as
    // `cov += d * d.transpose()` (so the same bits where no multiply-add is fused), whose shuffles and nine sums
    // took a tenth of the descriptor at 50,000 points.
    double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
    for (const auto& p : points) {
      const double across = view.across(p), along = view.along(p);
      w0 = std::min(w0, across), w1 = std::max(w1, across);
      d0 = std::min(d0, along), d1 = std::max(d1, along);
      top = std::max(top, -static_cast<double>(p.y()));
      const double x = static_cast<double>(p.x()) - mean.x(), y = static_cast<double>(p.y()) - mean.y(),
                   z = static_cast<double>(p.z()) - mean.z();
      xx += x * x, xy += x * y, xz += x * z, yy += y * y, yz += y * z, zz += z * z;
    }
    Eigen::Matrix3d cov;
    cov << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    Shape s{w1 - w0, d1 - d0, top, {}};
    s.axes.computeDirect(cov / static_cast<double>(points.size()));
    return s;
  }

  // The roughness's voxels, and its search: across the view and in height stretched, a round window of the
  // right aspect (see write_global).
  struct Roughness {
    Cloud<float> fine;
    Cloud<float> flat;  // (across, height stretched, 0)
    std::optional<DiscGrid<float>> lateral;
  };
  Roughness roughness_points(const Cloud<float>& points, const View& view) const {
    Roughness r;
    r.fine = downsampled(points, s_.roughness_leaf_m);
    const float squash = s_.roughness_window_m / s_.roughness_band_m;
    r.flat.reserve(r.fine.size());
    for (const auto& p : r.fine)
      r.flat.push_back(Point3<float>(static_cast<float>(view.across(p)), -p.y() * squash, 0));
    r.lateral.emplace(r.flat, s_.roughness_window_m);
    return r;
  }

  // The facing's tilt and the thickness (write_global): the depth plane fitted to the front view's voxels.
  struct Facing {
    float tilt = 0, thickness_median = 0, thickness_90 = 0;
  };
  Facing facing_of(const std::vector<ViewPoint>& front) const {
    if (front.empty()) return {};  // every voxel key overflowed (a tiny leaf): nothing to fit
    DepthPlaneSums global(front.front());
    for (const ViewPoint& p : front) global.add(p);
    const DepthPlaneSums::Fit plane = global.fit(s_.plane_min_spread_m);
    Facing f;
    f.tilt = static_cast<float>(std::atan(std::abs(plane.slope_height)) / (0.5 * std::numbers::pi));
    std::vector<double> off;
    off.reserve(front.size());
    for (const ViewPoint& p : front) off.push_back(std::abs(plane.residual(p)));
    f.thickness_median = quantile(off, 0.5);
    f.thickness_90 = quantile(off, 0.9);
    return f;
  }

  // extent (3), shape ratios (2), height profile (bands), depth spread (3), front roughness (2), front step (2),
  // front step share (1), facing (2), thickness (2).
  template <class E>
  void write_global(const View& view, const Shape& shape, const Cloud<float>& voxels, const Roughness& rough_points,
                    const std::vector<ViewPoint>& front, const Facing& facing, float* out, const E& exec) const {
    *out++ = static_cast<float>(shape.width);
    *out++ = static_cast<float>(shape.depth);
    *out++ = static_cast<float>(shape.top);
    const Eigen::Vector3d l = shape.axes.eigenvalues().cwiseMax(0.0);
    *out++ = l(2) > 0 ? static_cast<float>(l(1) / l(2)) : 0.0f;
    *out++ = l(2) > 0 ? static_cast<float>(l(0) / l(2)) : 0.0f;

    // Occupancy of the height bands, over voxels of the smallest radius's leaf (so density does not count).
    const std::size_t bands = s_.height_bands_m.size();
    std::vector<float> profile(bands, 0.0f);
    for (const auto& v : voxels) {
      const float h = -v.y();
      std::size_t b = 0;
      while (b + 1 < bands && h >= s_.height_bands_m[b + 1]) ++b;
      profile[b] += 1.0f / static_cast<float>(voxels.size());
    }
    for (float f : profile) *out++ = f;

    // Depth spread: the roughness of every point (see Settings), its median and 90th percentile, the share rough.
    // Neighbours: within roughness_window_m across the view and roughness_band_m in height, whatever their depth;
    // their depths are fitted by a line across the view. (Not a plane in height as well: along one LiDAR scan
    // line a point's height follows its depth, and a plane would explain foliage's depth jumps away.)
    const Cloud<float>& fine = rough_points.fine;
    const Cloud<float>& flat = rough_points.flat;
    const DiscGrid<float>& lateral = *rough_points.lateral;
    std::vector<double> point_roughness(fine.size());  // NaN: fewer than 3 neighbours, not counted
    exec.for_each_chunk(fine.size(), kQueriesPerChunk, [&](std::size_t b, std::size_t e, std::size_t) {
      for (std::size_t i = b; i < e; ++i) {
        double s0 = 0, su = 0, suu = 0, sd = 0, sud = 0, sdd = 0;
        const double d0 = view.along(fine[i]);
        lateral.for_each_within(flat[i], [&](std::uint32_t j, float) {
          const double u = flat[j].x() - flat[i].x(), d = view.along(fine[j]) - d0;
          s0 += 1, su += u, suu += u * u, sd += d, sud += u * d, sdd += d * d;
        });
        point_roughness[i] = std::numeric_limits<double>::quiet_NaN();
        if (s0 < 3) continue;
        // Residual of the least-squares line d = a + b u: var(d) - cov(u, d)^2 / var(u), per point.
        const double vu = suu / s0 - (su / s0) * (su / s0), vd = sdd / s0 - (sd / s0) * (sd / s0);
        const double cud = sud / s0 - (su / s0) * (sd / s0);
        const double residual = vu > 1e-12 ? vd - cud * cud / vu : vd;
        point_roughness[i] = std::sqrt(std::max(0.0, residual));
      }
    });
    std::vector<double> roughness;
    for (double v : point_roughness)
      if (!std::isnan(v)) roughness.push_back(v);
    std::size_t rough = 0;
    for (double v : roughness) rough += v > s_.rough_m;
    *out++ = quantile(roughness, 0.5);
    *out++ = quantile(roughness, 0.9);
    *out++ = share(rough, roughness.size());

    // Porosity in the front view: roughness and step of every voxel centroid (front_view.hpp).
    FrontView fv = front_view(front, s_.porosity_radius_m, s_.plane_min_spread_m, 3, exec);
    std::size_t steps = 0;
    for (double x : fv.step) steps += x > s_.porosity_step_m;
    *out++ = quantile(fv.roughness, 0.5);
    *out++ = quantile(fv.roughness, 0.9);
    *out++ = quantile(fv.step, 0.5);
    *out++ = quantile(fv.step, 0.9);
    *out++ = share(steps, fv.step.size());

    // Facing: the verticality of the object's normal (the eigenvector of its covariance's smallest eigenvalue) and
    // the tilt of its depth plane, atan(|depth slope per metre up|) / (pi / 2): 0 for a wall, 1 for a top seen from
    // above. Thickness: the median and 90th percentile of |depth - that plane|. The plane is fitted to the same
    // voxel centroids, so a dense camera's many points weigh no more than a LiDAR's few.
    *out++ = static_cast<float>(std::min(1.0, std::abs(shape.axes.eigenvectors().col(0).y())));
    *out++ = facing.tilt;
    *out++ = facing.thickness_median;
    *out++ = facing.thickness_90;
  }

  // The nearest-rank quantile, k = round(q (n - 1)); reorders v. Empty: 0.
  static float quantile(std::vector<double>& v, double q) {
    if (v.empty()) return 0.0f;
    const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return static_cast<float>(v[k]);
  }
  static float share(std::size_t part, std::size_t whole) {
    return whole ? static_cast<float>(part) / static_cast<float>(whole) : 0.0f;
  }

  DescriptorLayout make_layout() const {
    DescriptorLayout l{"local_geometry", "v2", 0, {}};
    // Settings that change the values belong in the version, so memories never mix two configurations.
    char buf[160];
    for (float r : s_.radii_m) std::snprintf(buf, sizeof buf, ":r%.9g", static_cast<double>(r)), l.version += buf;
    std::snprintf(buf, sizeof buf, ":leaf%.9g:min%zu:rough%.9g,%.9g,%.9g,%.9g:window%.9g,%.9g",
                  static_cast<double>(s_.leaf_fraction), s_.min_neighbors, static_cast<double>(s_.roughness_window_m),
                  static_cast<double>(s_.roughness_band_m), static_cast<double>(s_.roughness_leaf_m),
                  static_cast<double>(s_.rough_m), static_cast<double>(s_.window_height_m),
                  static_cast<double>(s_.window_half_width_m));
    l.version += buf;
    std::snprintf(buf, sizeof buf, ":porosity%.9g,%.9g,%.9g:plane%.9g", static_cast<double>(s_.porosity_leaf_fraction),
                  static_cast<double>(s_.porosity_radius_m), static_cast<double>(s_.porosity_step_m),
                  static_cast<double>(s_.plane_min_spread_m));
    l.version += buf;
    for (float h : s_.height_bands_m)
      std::snprintf(buf, sizeof buf, ":h%.9g", static_cast<double>(h)), l.version += buf;
    auto add = [&](std::string name, std::size_t size, float weight, float nominal) {
      l.blocks.push_back({std::move(name), l.dimension, size, weight, nominal});
      l.dimension += size;
    };
    const auto& w = s_.weights;
    const std::size_t radii = s_.radii_m.size();
    for (std::size_t r = 0; r < radii; ++r) {
      std::string at = "r";  // (one append at a time: GCC 12's -Wrestrict misfires on "r" + to_string at -O3)
      at.append(std::to_string(r + 1)).append(".");
      const float group = w.radii[std::min(r, w.radii.size() - 1)];
      for (const char* f : kFeatures) add(at + f, s_.histogram_bins, group / 5.0f, 0.1f);
      add(at + "sparse", 1, w.sparse / static_cast<float>(radii), 0.1f);
    }
    add("extent", 3, w.extent, 0.1f);
    add("shape_ratios", 2, w.shape_ratios, 0.1f);
    add("height_profile", s_.height_bands_m.size(), w.height_profile, 0.1f);
    add("depth_spread", 3, w.depth_spread, 0.05f);
    // Nominal scales: 2 cm for depths, 0.1 for shares and the facing's [0, 1] values.
    add("front_roughness", 2, w.porosity / 3, 0.02f);
    add("front_step", 2, w.porosity / 3, 0.02f);
    add("front_step_share", 1, w.porosity / 3, 0.1f);
    add("facing", 2, w.orientation / 2, 0.1f);
    add("thickness", 2, w.orientation / 2, 0.02f);
    return l;
  }

  Settings s_;
  DescriptorLayout layout_;
};

}  // namespace feeler
