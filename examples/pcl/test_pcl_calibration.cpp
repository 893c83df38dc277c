// Parity with PCL for the calibration estimators (paper II.B): sphere RANSAC vs SACMODEL_SPHERE with
// RandomSampleConsensus, rigid fit vs TransformationEstimationSVD, on the same seeded clouds.
#include <doctest/doctest.h>
#include <feeler/core/random.hpp>

#include <pcl/registration/transformation_estimation_svd.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_sphere.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <numbers>
#include <vector>

#include <feeler/geometry/rigid_fit.hpp>
#include <feeler/geometry/sphere_model.hpp>

#include "feeler_pcl.hpp"

namespace {

using CloudXyz = pcl::PointCloud<pcl::PointXYZ>;

/// A tip-sized sphere's surface with 1 mm radial noise, among uniform clutter.
CloudXyz sphere_in_clutter(std::uint64_t seed, const Eigen::Vector3d& center, double radius_m, int on_sphere,
                           int clutter) {
  feeler::SplitMix64 rng{seed};
  CloudXyz cloud;
  for (int i = 0; i < on_sphere; ++i) {
    // Every draw into a local (here and below): the order of a call's arguments is unspecified.
    const double dz = rng.normal(), dy = rng.normal(), dx = rng.normal();
    const Eigen::Vector3d d(dx, dy, dz);
    const Eigen::Vector3d p = center + (radius_m + 0.001 * rng.normal()) * d.normalized();
    cloud.push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
  }
  for (int i = 0; i < clutter; ++i) {
    const double z = rng.uniform(-0.2, 0.2), y = rng.uniform(-0.2, 0.2), x = rng.uniform(-0.2, 0.2);
    const Eigen::Vector3d p = center + Eigen::Vector3d(x, y, z);
    cloud.push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
  }
  return cloud;
}

}  // namespace

TEST_CASE("sphere RANSAC agrees with PCL's SACMODEL_SPHERE on a tip among clutter") {
  const Eigen::Vector3d truth_center(0.05, -0.1, 0.7);
  const double truth_radius_m = 0.04, threshold_m = 0.005;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    CAPTURE(seed);
    const CloudXyz cloud = sphere_in_clutter(seed, truth_center, truth_radius_m, 600, 400);

    feeler::Cloud<float> points;
    for (const auto& p : cloud) points.push_back({p.x, p.y, p.z});
    const auto ours = feeler::find_sphere(points, feeler::SphereModel<float>::Settings{},
                                          feeler::Ransac({.inlier_threshold = threshold_m}), seed);
    REQUIRE(ours.found());

    CloudXyz::Ptr input(new CloudXyz(cloud));
    pcl::SampleConsensusModelSphere<pcl::PointXYZ>::Ptr model(
        new pcl::SampleConsensusModelSphere<pcl::PointXYZ>(input));
    model->setRadiusLimits(0.005, 0.25);  // the same limits as SphereModel's defaults
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, threshold_m);
    ransac.setMaxIterations(1000);
    ransac.setProbability(0.99);
    REQUIRE(ransac.computeModel());
    pcl::Indices theirs_inliers;
    ransac.getInliers(theirs_inliers);
    Eigen::VectorXf sampled, theirs;
    ransac.getModelCoefficients(sampled);
    model->optimizeModelCoefficients(theirs_inliers, sampled, theirs);  // the least-squares refit, as ours
    model->selectWithinDistance(theirs, threshold_m, theirs_inliers);

    const Eigen::Vector3d our_center = ours.model->center.cast<double>();
    const Eigen::Vector3d their_center = theirs.head<3>().cast<double>();
    CHECK((our_center - their_center).norm() < 0.001);
    CHECK(std::abs(double(ours.model->radius_m) - double(theirs[3])) < 0.001);
    CHECK((our_center - truth_center).norm() < 0.002);  // and both are right, not just alike
    CHECK(std::abs(double(ours.model->radius_m) - truth_radius_m) < 0.002);

    // PCL's own distance applied to our model counts the inliers we found.
    Eigen::VectorXf ours_as_pcl(4);
    ours_as_pcl << ours.model->center.x(), ours.model->center.y(), ours.model->center.z(), ours.model->radius_m;
    const auto counted = model->countWithinDistance(ours_as_pcl, threshold_m);
    CHECK(std::abs(static_cast<long>(counted) - static_cast<long>(ours.inliers.size())) <= 2);  // float vs double

    std::vector<int> shared;
    std::vector<int> ours_sorted(ours.inliers.begin(), ours.inliers.end()),
        theirs_sorted(theirs_inliers.begin(), theirs_inliers.end());
    std::sort(theirs_sorted.begin(), theirs_sorted.end());
    std::set_intersection(ours_sorted.begin(), ours_sorted.end(), theirs_sorted.begin(), theirs_sorted.end(),
                          std::back_inserter(shared));
    const double jaccard = double(shared.size()) / double(ours_sorted.size() + theirs_sorted.size() - shared.size());
    CHECK(jaccard > 0.95);
  }
}

TEST_CASE_TEMPLATE("rigid fit equals TransformationEstimationSVD on the same pairs", S, float, double) {
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    CAPTURE(seed);
    feeler::SplitMix64 rng{seed};
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    const double az = rng.normal(), ay = rng.normal(), ax = rng.normal(), angle = rng.uniform(-1, 1);
    truth.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d(ax, ay, az).normalized()).toRotationMatrix();
    const double tz = rng.uniform(0, 0.5), ty = rng.uniform(-0.3, 0.3), tx = rng.uniform(-0.3, 0.3);
    truth.translation() = Eigen::Vector3d(tx, ty, tz);
    CloudXyz src, dst;
    for (int i = 0; i < 40; ++i) {
      const double az = rng.uniform(0.4, 1.0), ay = rng.uniform(-0.3, 0.3), ax = rng.uniform(-0.4, 0.4);
      const Eigen::Vector3d a(ax, ay, az);
      const double nz = rng.normal(), ny = rng.normal(), nx = rng.normal();
      const Eigen::Vector3d b = truth * a + 0.002 * Eigen::Vector3d(nx, ny, nz);
      src.push_back(pcl::PointXYZ(float(a.x()), float(a.y()), float(a.z())));
      dst.push_back(pcl::PointXYZ(float(b.x()), float(b.y()), float(b.z())));
    }

    const auto ours = feeler::RigidFitter<S>().fit(src, dst);  // PCL clouds read through the adapter
    REQUIRE(ours.ok());
    Eigen::Matrix4d theirs = Eigen::Matrix4d::Zero();  // PCL leaves it unset on too few pairs
    pcl::registration::TransformationEstimationSVD<pcl::PointXYZ, pcl::PointXYZ, double>().estimateRigidTransformation(
        src, dst, theirs);

    const double tolerance = std::is_same_v<S, float> ? 1e-5 : 1e-9;
    CHECK((ours.T_dst_src.matrix().template cast<double>() - theirs).cwiseAbs().maxCoeff() < tolerance);
    CHECK((theirs - truth.matrix()).cwiseAbs().maxCoeff() < 0.01);  // the shared answer is the right one
  }
}
