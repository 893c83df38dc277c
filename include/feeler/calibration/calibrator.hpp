// The babbling calibration of thesis Algorithm 1 (paper II.B): learn the background, move the
// antenna through poses, find the spherical tip in each frame, fit T_antenna_camera to the pairs.
#pragma once

#include <concepts>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "feeler/antenna/driver.hpp"
#include "feeler/antenna/kinematics.hpp"
#include "feeler/calibration/babbling.hpp"
#include "feeler/calibration/depth_source.hpp"
#include "feeler/cloud/background_model.hpp"
#include "feeler/core/check.hpp"
#include "feeler/geometry/rigid_fit.hpp"
#include "feeler/geometry/sphere_model.hpp"

namespace feeler {

/// What became of one babbling pose.
enum class PoseOutcome {
  Used,           ///< tip found; its pair is in the fit
  OutsideLimits,  ///< the pose breaks the kinematic limits: not commanded
  Blocked,        ///< the antenna was stopped: its tip is not at the commanded point
  Fault,          ///< the driver reported a fault (see PoseReport::message)
  NoForeground,   ///< nothing new in the frame (Algorithm 1, line 19)
  NoTip,          ///< foreground, but no sphere in it (Algorithm 1, line 23)
  OutlierPair,    ///< tip found, but the pair disagrees with the transform of the others
};

inline const char* to_string(PoseOutcome o) {
  switch (o) {
    case PoseOutcome::Used:
      return "used";
    case PoseOutcome::OutsideLimits:
      return "outside the joint limits";
    case PoseOutcome::Blocked:
      return "blocked";
    case PoseOutcome::Fault:
      return "driver fault";
    case PoseOutcome::NoForeground:
      return "no foreground";
    case PoseOutcome::NoTip:
      return "no tip found";
    case PoseOutcome::OutlierPair:
      return "outlier pair";
  }
  return "unknown";
}

struct PoseReport {
  JointTarget target;
  PoseOutcome outcome = PoseOutcome::NoTip;
  Eigen::Vector3d tip_antenna_m = Eigen::Vector3d::Zero();  ///< commanded tip centre in A
  std::optional<Eigen::Vector3d> tip_camera_m;              ///< sphere centre found in C
  double tip_radius_m = 0;                                  ///< radius of that sphere
  std::size_t foreground_points = 0;
  std::size_t tip_inliers = 0;
  std::optional<double> residual_m;  ///< |T tip_camera - tip_antenna| once fitted (Used, OutlierPair)
  std::string message;               ///< the driver's message on a fault
};

enum class CalibrationStatus {
  Ok,
  ParkFailed,  ///< the move to park_pose before learning the background did not reach it
  TooFewTips,  ///< fewer tips found than the rigid fit's min_pairs
  FitRefused,  ///< the rigid fit refused the pairs (see CalibrationResult::fit_status)
};

inline const char* to_string(CalibrationStatus s) {
  switch (s) {
    case CalibrationStatus::Ok:
      return "ok";
    case CalibrationStatus::ParkFailed:
      return "could not park the antenna for the background";
    case CalibrationStatus::TooFewTips:
      return "too few tips found";
    case CalibrationStatus::FitRefused:
      return "rigid fit refused the pairs";
  }
  return "unknown";
}

struct CalibrationResult {
  CalibrationStatus status = CalibrationStatus::TooFewTips;
  RigidFitStatus fit_status = RigidFitStatus::TooFewPairs;
  /// Maps camera points into the antenna frame; identity unless ok().
  Eigen::Transform<double, 3, Eigen::Isometry> T_antenna_camera =
      Eigen::Transform<double, 3, Eigen::Isometry>::Identity();
  double rms_m = 0;               ///< RMS residual of the used pairs
  double max_residual_m = 0;      ///< largest residual of a used pair
  std::vector<PoseReport> poses;  ///< one per requested pose, in order
  BackgroundCounts background;    ///< of the last background frame (voxels: of all of them)
  std::size_t count(PoseOutcome o) const {
    std::size_t n = 0;
    for (const PoseReport& p : poses) n += p.outcome == o;
    return n;
  }
  bool ok() const { return status == CalibrationStatus::Ok; }
};

/// Runs Algorithm 1, except that a pose whose tip is not found is skipped and counted instead of
/// retried (the paper retries the same pose until found, which never ends for a hidden pose).
///
/// Tip convention: the sphere centre IS the commanded tip point, i.e. the driver's extension_m
/// runs from the pan-tilt joint to the centre of the tip sphere. If your extension is measured to
/// the end of the ball, set tip_center_offset_m = -radius.
template <std::floating_point S = float>
class Calibrator {
 public:
  struct Settings {
    typename BackgroundModel<S>::Settings background{};
    /// Frames whose union is the background. Not in the paper (one frame): a few frames cover
    /// the pixels that flicker at depth edges.
    std::size_t background_frames = 3;
    /// Moved to before the background is learned, so the antenna is out of view. nullopt: the
    /// caller has already put it there.
    std::optional<JointTarget> park_pose{};
    /// The tip sphere, radius known: set yours. Not in the paper (its tip is "a spheroid"); 2 cm,
    /// +-25% for the 4-point hypotheses. A free radius is possible (known_radius_m = nullopt) but
    /// fragile: a large sphere grazing the antenna rod can collect more inliers than the tip.
    /// The camera sits at the origin of its frame: only the tip's camera-facing half counts and
    /// the inliers must cover it; samples are drawn within a tip diameter of each other (change
    /// sample_radius_m with known_radius_m).
    typename SphereModel<S>::Settings tip{.radius_min_m = S(0.015),
                                          .radius_max_m = S(0.025),
                                          .known_radius_m = S(0.02),
                                          .viewpoint = Point3<S>::Zero(),
                                          .min_cap_spread = S(0.1),
                                          .sample_radius_m = S(0.04)};
    /// Tip RANSAC: 5 mm inlier band, 30 inliers at least, no minimum share (the rod or a passer-by
    /// can outnumber the tip many times). Not in the paper.
    Ransac::Settings tip_ransac{.inlier_threshold = 0.005, .min_inliers = 30, .min_inlier_ratio = 0.0};
    /// Pairs to transform: outlier pairs (tip seen where the antenna was not) rejected by RANSAC
    /// with a 1 cm band. Not in the paper.
    typename RigidFitter<double>::Settings fit{
        .reject_outliers = true, .ransac = {.inlier_threshold = 0.01, .min_inliers = 4, .min_inlier_ratio = 0.5}};
    /// Signed distance along the antenna from the commanded tip point to the sphere centre.
    double tip_center_offset_m = 0;
    std::uint64_t seed = 1;  ///< tip RANSAC of pose i uses seed + i; the pair RANSAC uses fit.seed
  };

  Calibrator() : Calibrator(Settings{}) {}
  explicit Calibrator(const Settings& s) : s_(s), background_(s.background), ransac_(s.tip_ransac), fitter_(s.fit) {
    FEELER_CHECK(s.background_frames >= 1, "Calibrator::Settings", "background_frames must be >= 1");
    FEELER_CHECK(std::isfinite(s.tip_center_offset_m), "Calibrator::Settings", "tip_center_offset_m must be finite");
    (void)SphereModel<S>(std::span<const Point3<S>>(), s.tip);  // validates the tip settings now
  }

  const Settings& settings() const { return s_; }
  const BackgroundModel<S>& background() const { return background_; }

  /// Calibrates with the default babbling grid of `kinematics`.
  template <AntennaDriver D, DepthSource Src>
  requires std::same_as<scalar_t<depth_cloud_t<Src>>, S> CalibrationResult
  calibrate(D& driver, Src& camera, const AntennaKinematics& kinematics) {
    const std::vector<JointTarget> poses = babbling_poses(kinematics);
    return calibrate(driver, camera, kinematics, poses);
  }

  template <AntennaDriver D, DepthSource Src>
  requires std::same_as<scalar_t<depth_cloud_t<Src>>, S> CalibrationResult
  calibrate(D& driver, Src& camera, const AntennaKinematics& kinematics, std::span<const JointTarget> poses) {
    CalibrationResult out;
    if (s_.park_pose) {
      FEELER_CHECK(kinematics.within_limits(*s_.park_pose), "Calibrator::calibrate",
                   "park_pose breaks the joint limits");
      if (driver.move_to(*s_.park_pose).status != MoveStatus::Reached) {
        out.status = CalibrationStatus::ParkFailed;
        return out;
      }
    }
    background_.clear();
    for (std::size_t f = 0; f < s_.background_frames; ++f) out.background = background_.add(camera.capture());

    std::vector<Eigen::Vector3d> tips_camera, tips_antenna;
    std::vector<std::size_t> pose_of_pair;
    out.poses.resize(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      PoseReport& report = out.poses[i];
      report.target = poses[i];
      JointTarget centre = poses[i];
      centre.extension_m += s_.tip_center_offset_m;
      report.tip_antenna_m = AntennaKinematics::forward(centre);
      if (!kinematics.within_limits(poses[i])) {
        report.outcome = PoseOutcome::OutsideLimits;
        continue;
      }
      const MoveResult move = driver.move_to(poses[i]);
      if (move.status != MoveStatus::Reached) {
        report.outcome = move.status == MoveStatus::Blocked ? PoseOutcome::Blocked : PoseOutcome::Fault;
        report.message = move.message;
        continue;
      }
      background_.foreground_into(camera.capture(), foreground_);
      report.foreground_points = foreground_.points.size();
      if (foreground_.points.empty()) {
        report.outcome = PoseOutcome::NoForeground;
        continue;
      }
      const auto tip = find_sphere(foreground_.points, s_.tip, ransac_, s_.seed + i);
      if (!tip.found()) {
        report.outcome = PoseOutcome::NoTip;
        continue;
      }
      report.tip_camera_m = tip.model->center.template cast<double>();
      report.tip_radius_m = double(tip.model->radius_m);
      report.tip_inliers = tip.inliers.size();
      report.outcome = PoseOutcome::Used;
      tips_camera.push_back(*report.tip_camera_m);
      tips_antenna.push_back(report.tip_antenna_m);
      pose_of_pair.push_back(i);
    }

    if (tips_camera.size() < fitter_.settings().min_pairs) return out;  // TooFewTips
    const RigidFitResult<double> fit = fitter_.fit(tips_camera, tips_antenna);
    out.fit_status = fit.status;
    if (!fit.ok()) {
      out.status = CalibrationStatus::FitRefused;
      return out;
    }
    std::vector<bool> inlier(tips_camera.size(), false);
    for (std::uint32_t k : fit.inliers) inlier[k] = true;
    for (std::size_t k = 0; k < pose_of_pair.size(); ++k) {
      PoseReport& report = out.poses[pose_of_pair[k]];
      report.residual_m = fit.residuals_m[k];
      if (!inlier[k]) report.outcome = PoseOutcome::OutlierPair;
    }
    out.status = CalibrationStatus::Ok;
    out.T_antenna_camera = fit.T_dst_src;
    out.rms_m = fit.rms_m;
    out.max_residual_m = fit.max_residual_m;
    return out;
  }

 private:
  Settings s_;
  BackgroundModel<S> background_;
  Ransac ransac_;
  RigidFitter<double> fitter_;
  Foreground<S> foreground_;  // reused across poses
};

}  // namespace feeler
