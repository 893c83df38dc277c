// Pan-tilt-extension kinematics of the telescopic antenna (paper II.B: "a simple tridimensional
// transformation from cartesian to polar coordinates"), with the joint and reach limits.
//
// Antenna frame A: origin at the pan-tilt joint, x right, y down, z forward (camera convention
// at pan = tilt = 0). Pan turns about -y (positive pan points the antenna to the right, +x);
// tilt raises it (positive tilt points up, -y). The tip sits `extension_m` from the joint:
//   tip = extension * (sin(pan) cos(tilt), -sin(tilt), cos(pan) cos(tilt)).
#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <optional>

#include <Eigen/Core>

#include "feeler/core/check.hpp"

namespace feeler {

/// A joint-space command for the antenna. Double: it goes to hardware, not through the hot loops.
struct JointTarget {
  double pan_rad = 0;
  double tilt_rad = 0;
  double extension_m = 0;  ///< joint to tip
};

/// Why a cartesian point has no joint target.
enum class Reach { Ok, TooClose, TooFar, PanLimit, TiltLimit, NonFinite };

inline const char* to_string(Reach r) {
  switch (r) {
    case Reach::Ok:
      return "reachable";
    case Reach::TooClose:
      return "closer than the retracted antenna";
    case Reach::TooFar:
      return "beyond the maximum extension";
    case Reach::PanLimit:
      return "outside the pan range";
    case Reach::TiltLimit:
      return "outside the tilt range";
    case Reach::NonFinite:
      return "not a finite point";
  }
  return "unknown";
}

struct IkResult {
  JointTarget target;  ///< meaningful only when reach == Reach::Ok
  Reach reach = Reach::NonFinite;
  bool ok() const { return reach == Reach::Ok; }
};

class AntennaKinematics {
 public:
  /// Paper robot (II, Fig. 2): 180 degrees of pan and of tilt, up to 1 m of extension.
  struct Settings {
    double pan_min_rad = -std::numbers::pi / 2;
    double pan_max_rad = std::numbers::pi / 2;
    double tilt_min_rad = -std::numbers::pi / 2;
    double tilt_max_rad = std::numbers::pi / 2;
    double extension_min_m = 0.05;  ///< retracted length; not in the paper (documented default)
    double extension_max_m = 1.0;   ///< paper: "capable of stretching up to 1 m"
  };

  AntennaKinematics() : AntennaKinematics(Settings{}) {}
  explicit AntennaKinematics(const Settings& s) : s_(s) {
    const char* where = "AntennaKinematics::Settings";
    FEELER_CHECK(std::isfinite(s.pan_min_rad) && std::isfinite(s.pan_max_rad) && s.pan_min_rad <= s.pan_max_rad, where,
                 "pan range must be finite with pan_min_rad <= pan_max_rad");
    FEELER_CHECK(s.pan_min_rad >= -std::numbers::pi && s.pan_max_rad <= std::numbers::pi, where,
                 "pan range must lie in [-pi, pi]");
    FEELER_CHECK(std::isfinite(s.tilt_min_rad) && std::isfinite(s.tilt_max_rad) && s.tilt_min_rad <= s.tilt_max_rad,
                 where, "tilt range must be finite with tilt_min_rad <= tilt_max_rad");
    FEELER_CHECK(s.tilt_min_rad >= -std::numbers::pi / 2 && s.tilt_max_rad <= std::numbers::pi / 2, where,
                 "tilt range must lie in [-pi/2, pi/2]");
    FEELER_CHECK(std::isfinite(s.extension_max_m) && s.extension_min_m >= 0 && s.extension_min_m < s.extension_max_m,
                 where, "need 0 <= extension_min_m < extension_max_m, finite");
  }

  const Settings& settings() const { return s_; }

  /// Tip position in A for a joint target (no limit check: forward kinematics of any command).
  static Eigen::Vector3d forward(const JointTarget& t) {
    const double c = std::cos(t.tilt_rad);
    return t.extension_m * Eigen::Vector3d(std::sin(t.pan_rad) * c, -std::sin(t.tilt_rad), std::cos(t.pan_rad) * c);
  }

  /// Joint target that puts the tip at p (in A), or why none exists within the limits.
  /// Never clamps: an unreachable point is reported, not moved.
  template <class Derived>
  IkResult inverse(const Eigen::MatrixBase<Derived>& p_in) const {
    const Eigen::Vector3d p = p_in.template cast<double>();
    IkResult r;
    if (!p.allFinite()) return r;
    const double range = p.norm();
    const double horizontal = std::hypot(p.x(), p.z());
    r.target = {std::atan2(p.x(), p.z()), std::atan2(-p.y(), horizontal), range};
    if (horizontal == 0) r.target.pan_rad = 0;  // straight up or down: pan is free, pick 0
    constexpr double eps = limit_tolerance;
    r.reach = range < s_.extension_min_m - eps                               ? Reach::TooClose
              : range > s_.extension_max_m + eps                             ? Reach::TooFar
              : !within(r.target.pan_rad, s_.pan_min_rad, s_.pan_max_rad)    ? Reach::PanLimit
              : !within(r.target.tilt_rad, s_.tilt_min_rad, s_.tilt_max_rad) ? Reach::TiltLimit
                                                                             : Reach::Ok;
    return r;
  }

  /// inverse(p).reach, the same answer for every p (where no multiply-add is fused: both then round alike), without
  /// the joints: for testing many points (the planner's candidates), at about a quarter of the cost. The angles are
  /// compared with the limits through an arctangent polynomial (approximate_atan2) that is within kAngleBound of
  /// atan2; only an angle that close to a limit takes inverse() itself.
  template <class Derived>
  Reach reach(const Eigen::MatrixBase<Derived>& p_in) const {
    const Eigen::Vector3d p = p_in.template cast<double>();
    if (!p.allFinite()) return Reach::NonFinite;
    const double range = p.norm();  // inverse()'s, to the bit
    constexpr double eps = limit_tolerance;
    if (range < s_.extension_min_m - eps) return Reach::TooClose;
    if (range > s_.extension_max_m + eps) return Reach::TooFar;
    if (!(range >= kSmallestApproximatedRange)) return inverse(p).reach;
    const Within pan = p.x() == 0 && p.z() == 0  // inverse()'s horizontal == 0: pan 0
                           ? surely_within(0.0, s_.pan_min_rad, s_.pan_max_rad, 0.0)
                           : surely_within(approximate_atan2(p.x(), p.z()), s_.pan_min_rad, s_.pan_max_rad);
    if (pan == Within::Unsure) return inverse(p).reach;
    if (pan == Within::No) return Reach::PanLimit;
    // Within a few roundings of inverse()'s hypot. No square overflows: their sum with y's is range^2, finite here.
    const double horizontal = std::sqrt(p.x() * p.x() + p.z() * p.z());
    const Within tilt = surely_within(approximate_atan2(-p.y(), horizontal), s_.tilt_min_rad, s_.tilt_max_rad);
    if (tilt == Within::Unsure) return inverse(p).reach;
    return tilt == Within::Yes ? Reach::Ok : Reach::TiltLimit;
  }
  /// Below this range reach() leaves the angles to inverse(): the squares of its components could lose digits to
  /// underflow (at about 1e-154).
  static constexpr double kSmallestApproximatedRange = 1e-100;

  /// How far approximate_atan2 may be from std::atan2: 40 times the polynomial's error, 2.5e-7 over a dense
  /// sampling of [0, 1], which also covers the roundings of its evaluation (about 1e-15).
  static constexpr double kAngleBound = 1e-5;
  /// atan2(y, x) of finite values, within kAngleBound, the sign of a zero y kept as atan2 keeps it: atan(t) =
  /// t P(t^2) on t = min / max of |x| and |y| in [0, 1], then the octant. P: degree 6, fitted by least squares on
  /// 4,000 Chebyshev nodes of [0, 1], reweighted by the error (Lawson) towards the smallest largest error.
  static double approximate_atan2(double y, double x) {
    const double ax = std::abs(x), ay = std::abs(y), hi = std::max(ax, ay);
    if (hi == 0) return std::atan2(y, x);
    const double t = std::min(ax, ay) / hi, t2 = t * t;
    double a = 0.006811792826753593;
    for (double c : {-0.033604219447745526, 0.07962367158820081, -0.13233342098019385, 0.19807815585953142,
                     -0.3331736806138994, 0.9999961115548089})
      a = a * t2 + c;
    a *= t;
    if (ay > ax) a = std::numbers::pi / 2 - a;
    if (x < 0) a = std::numbers::pi - a;
    return std::signbit(y) ? -a : a;
  }

  /// Whether a joint target respects every limit.
  bool within_limits(const JointTarget& t) const {
    return within(t.pan_rad, s_.pan_min_rad, s_.pan_max_rad) && within(t.tilt_rad, s_.tilt_min_rad, s_.tilt_max_rad) &&
           within(t.extension_m, s_.extension_min_m, s_.extension_max_m);
  }

 private:
  static constexpr double limit_tolerance = 1e-12;  // IK of FK at a limit must stay reachable
  static bool within(double v, double lo, double hi) {
    return std::isfinite(v) && v >= lo - limit_tolerance && v <= hi + limit_tolerance;
  }
  /// Whether within(v, lo, hi) holds for every v within `bound` of `approx` (Yes), for none (No), or cannot be told.
  enum class Within { Yes, No, Unsure };
  static Within surely_within(double approx, double lo, double hi, double bound = kAngleBound) {
    const double a = lo - limit_tolerance, b = hi + limit_tolerance;  // within()'s thresholds, to the bit
    if (approx - bound >= a && approx + bound <= b) return Within::Yes;
    if (approx + bound < a || approx - bound > b) return Within::No;
    return Within::Unsure;
  }
  Settings s_;
};

}  // namespace feeler
