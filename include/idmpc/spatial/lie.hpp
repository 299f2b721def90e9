#pragma once

// Exponential and logarithm maps of SO(3) and SE(3), and their right Jacobians.
//
// Conventions: se(3) tangent vectors are nu = (v, w), linear first. exp6(nu) is the placement
// reached from the identity by the constant body twist nu over unit time. The right
// Jacobian Jr(x) satisfies exp(x + dx) = exp(x) exp(Jr(x) dx) to first order;
// Jlog3/Jlog6 are their inverses, i.e. the derivative of log(M exp(d)) at d = 0 composed so
// that log(exp(x) exp(d)) = x + Jr(x)^-1 d.

#include "idmpc/spatial/fwd.hpp"
#include "idmpc/spatial/motion.hpp"
#include "idmpc/spatial/se3.hpp"

namespace idmpc {

/// Rotation matrix of the rotation vector w (Rodrigues).
Mat3 exp3(const Vec3& w);
/// Rotation vector of R, with angle in [0, pi].
Vec3 log3(const Mat3& R);
/// Right Jacobian of exp3 at w.
Mat3 Jexp3(const Vec3& w);
/// Inverse of the right Jacobian of exp3 at w (the Jacobian of log3 from the right).
Mat3 Jlog3(const Vec3& w);

/// Placement of the body twist nu = (v, w) integrated over unit time.
SE3 exp6(const Motion& nu);
inline SE3 exp6(const Vec6& nu) { return exp6(Motion(nu)); }
/// The twist nu with exp6(nu) = M.
Motion log6(const SE3& M);
/// Right Jacobian of exp6 at nu (6x6, linear first).
Mat6 Jexp6(const Motion& nu);
inline Mat6 Jexp6(const Vec6& nu) { return Jexp6(Motion(nu)); }
/// Inverse of the right Jacobian of exp6 at nu.
Mat6 Jlog6(const Motion& nu);
inline Mat6 Jlog6(const Vec6& nu) { return Jlog6(Motion(nu)); }

/// Quaternion (unit, any sign) to rotation matrix and back (xyzw storage order in vectors).
inline Mat3 quatToRotation(const Vec4& xyzw) {
  return Quat(xyzw[3], xyzw[0], xyzw[1], xyzw[2]).normalized().toRotationMatrix();
}
inline Vec4 rotationToQuat(const Mat3& R) {
  Quat q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  return Vec4(q.x(), q.y(), q.z(), q.w());
}

}  // namespace idmpc
