// SphereModel's inlier test without a square root (paper II.B's tip): a point is an
// inlier when | |p - c| - r | <= t, i.e. when |p - c|^2 lies in [(r - t)^2, (r + t)^2], and,
// with a viewpoint, when p is on the sphere's camera-facing side. The squared test is decided with
// a margin for rounding: a point clearly inside or outside is decided here, one within rounding
// of an edge is "unsure" and the caller asks SphereModel::distance itself, so every answer equals
// distance(sphere, i) <= t point for point. Four points at a time on float clouds (core/simd.hpp).
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>

#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/simd.hpp"

namespace feeler::detail {

/// The bounds of the squared tests for one hypothesis.
template <class S>
struct SphereBand {
  Point3<S> center;
  S sure_lo2, sure_hi2;    ///< |p - c|^2 within: an inlier of the band whatever the rounding
  S maybe_lo2, maybe_hi2;  ///< |p - c|^2 outside: an outlier whatever the rounding
  bool has_view = false;
  Point3<S> view = Point3<S>::Zero();
  /// distance() hides p when (p - c).(v - p) < -0.2 |p - c| |v - p|; squared, against
  /// 0.04 |p - c|^2 |v - p|^2 times these (1 -+ a margin): below visible_sure it is seen, above
  /// hidden_sure (and the dot product negative) it is hidden.
  S visible_sure = 0, hidden_sure = 0;
};

/// The band of sphere (c, r) at threshold t. Margins: e (r + t) on the length, e = 64 float or
/// double epsilons, about 30 times the rounding of |p - c| and of distance()'s own subtraction;
/// 1024 epsilons on the viewpoint test, whose dot product loses up to ~30 roundings to cancellation.
template <class S>
SphereBand<S> make_band(const Point3<S>& c, S r, double t, const std::optional<Point3<S>>& viewpoint) {
  const double eps = std::numeric_limits<S>::epsilon();
  const double lo = std::max(double(r) - t, 0.0), hi = double(r) + t, m = 64 * eps * hi;
  SphereBand<S> b;
  b.center = c;
  b.sure_lo2 = lo > 0 ? S((lo + m) * (lo + m)) : S(0);
  b.sure_hi2 = S((hi - m) * (hi - m));
  b.maybe_lo2 = lo > m ? S((lo - m) * (lo - m)) : S(0);
  b.maybe_hi2 = S((hi + m) * (hi + m));
  if (viewpoint) {
    b.has_view = true;
    b.view = *viewpoint;
    b.visible_sure = S(0.04 * (1 - 1024 * eps));
    b.hidden_sure = S(0.04 * (1 + 1024 * eps));
  }
  return b;
}

enum class BandVerdict { Out, In, Unsure };

/// One point against the band (any scalar, any cloud).
template <class S>
BandVerdict classify(const SphereBand<S>& b, const Point3<S>& p) {
  const Point3<S> d = p - b.center;
  const S d2 = d.x() * d.x() + d.y() * d.y() + d.z() * d.z();
  if (!(d2 >= b.maybe_lo2 && d2 <= b.maybe_hi2)) return BandVerdict::Out;  // NaN: out, as distance()
  bool sure = d2 >= b.sure_lo2 && d2 <= b.sure_hi2;
  if (b.has_view) {
    const Point3<S> v = b.view - p;
    const S dot = d.x() * v.x() + d.y() * v.y() + d.z() * v.z();
    const S q = d2 * (v.x() * v.x() + v.y() * v.y() + v.z() * v.z()), dot2 = dot * dot;
    if (dot < 0 && dot2 > q * b.hidden_sure) return BandVerdict::Out;
    sure = sure && (dot >= 0 || dot2 < q * b.visible_sure);
  }
  return sure ? BandVerdict::In : BandVerdict::Unsure;
}

/// The band broadcast to four lanes.
struct SphereBandLanes {
  simd::Float4 cx, cy, cz, sure_lo2, sure_hi2, maybe_lo2, maybe_hi2, vx, vy, vz, visible_sure, hidden_sure;
  explicit SphereBandLanes(const SphereBand<float>& b)
      : cx(b.center.x()),
        cy(b.center.y()),
        cz(b.center.z()),
        sure_lo2(b.sure_lo2),
        sure_hi2(b.sure_hi2),
        maybe_lo2(b.maybe_lo2),
        maybe_hi2(b.maybe_hi2),
        vx(b.view.x()),
        vy(b.view.y()),
        vz(b.view.z()),
        visible_sure(b.visible_sure),
        hidden_sure(b.hidden_sure) {}
};

/// Lane bits of a block: surely inliers, and unsure (for distance() to decide).
struct BlockVerdict {
  unsigned in = 0, unsure = 0;
};

/// classify() on four points, the same bounds in the same arithmetic. The viewpoint test runs
/// only for blocks with a lane in the band (most blocks of a wrong hypothesis have none).
template <bool View>
FEELER_ALWAYS_INLINE inline BlockVerdict classify_block(const SphereBandLanes& b, const PointBlock& p) {
  using simd::Float4;
  const Float4 dx = p.x - b.cx, dy = p.y - b.cy, dz = p.z - b.cz;
  const Float4 d2 = dx * dx + dy * dy + dz * dz;
  Mask4 maybe = d2 >= b.maybe_lo2 && d2 <= b.maybe_hi2;
  if constexpr (View) {
    if (simd::stdx::none_of(maybe)) return {};
  }
  Mask4 sure = d2 >= b.sure_lo2 && d2 <= b.sure_hi2;  // within maybe: its bounds are wider
  if constexpr (View) {
    const Float4 vx = b.vx - p.x, vy = b.vy - p.y, vz = b.vz - p.z;
    const Float4 dot = dx * vx + dy * vy + dz * vz;
    const Float4 q = d2 * (vx * vx + vy * vy + vz * vz), dot2 = dot * dot;
    const Float4 zero(0.0f);
    maybe = maybe && !(dot < zero && dot2 > q * b.hidden_sure);
    sure = sure && maybe && (dot >= zero || dot2 < q * b.visible_sure);
  }
  const unsigned in = simd::bits(sure);
  return {in, simd::bits(maybe) & ~in};
}

/// Set bits of a 4-bit mask (SSE2 has no popcnt instruction; a table is two instructions).
inline unsigned popcount4(unsigned m) {
  static constexpr unsigned char table[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
  return table[m & 0xF];
}

}  // namespace feeler::detail
