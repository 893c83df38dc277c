// The rotation that turns one direction onto another: the sim's leaf and blade frames, and the agent's
// levelling of an estimated ground plane (paper II.C takes heights above the ground).
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace feeler {

/// The smallest rotation turning direction `from` onto direction `to` (neither zero). Where the two are not
/// opposite it is Eigen's Quaternion::FromTwoVectors bit for bit. FromTwoVectors finds the axis of opposite
/// directions with a JacobiSVD, whose instantiation costs about 4 s of compile in every translation unit that
/// names it; here nearly opposite directions (cosine below -1 + Eigen's dummy precision) turn half a turn about an
/// axis perpendicular to `from`, then the short way from -`from` onto `to`.
template <class S>
Eigen::Quaternion<S> rotation_between(const Eigen::Matrix<S, 3, 1>& from, const Eigen::Matrix<S, 3, 1>& to) {
  const Eigen::Matrix<S, 3, 1> v0 = from.normalized();
  const Eigen::Matrix<S, 3, 1> v1 = to.normalized();
  const S c = v1.dot(v0);
  Eigen::Quaternion<S> q;
  if (c < S(-1) + Eigen::NumTraits<S>::dummy_precision()) {
    Eigen::Index least = 0;
    v0.cwiseAbs().minCoeff(&least);
    Eigen::Quaternion<S> half_turn;  // about an axis perpendicular to `from`: it turns `from` onto -`from`
    half_turn.w() = 0;
    half_turn.vec() = v0.cross(Eigen::Matrix<S, 3, 1>::Unit(least)).normalized();
    return rotation_between<S>(-v0, v1) * half_turn;  // -from and `to` are close: the branch below
  }
  const Eigen::Matrix<S, 3, 1> axis = v0.cross(v1);
  const S s = std::sqrt((S(1) + c) * S(2));
  const S invs = S(1) / s;
  q.vec() = axis * invs;
  q.w() = s * S(0.5);
  return q;
}

}  // namespace feeler
