#pragma once

#include "idmpc/spatial/force.hpp"
#include "idmpc/spatial/fwd.hpp"
#include "idmpc/spatial/motion.hpp"

namespace idmpc {

/// A rigid transform aMb: the placement of frame b in frame a. `R` rotates b-coordinates
/// into a-coordinates, `p` is the origin of b in a. Applied to a point: x_a = R x_b + p.
struct SE3 {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();

  SE3() = default;
  SE3(const Mat3& rotation, const Vec3& translation) : R(rotation), p(translation) {}

  static SE3 Identity() { return SE3(); }

  /// aMb * bMc = aMc.
  SE3 operator*(const SE3& bMc) const { return SE3(R * bMc.R, R * bMc.p + p); }
  SE3 inverse() const { return SE3(R.transpose(), -(R.transpose() * p)); }
  /// this^-1 * aMc, without forming the inverse.
  SE3 actInv(const SE3& aMc) const {
    return SE3(R.transpose() * aMc.R, R.transpose() * (aMc.p - p));
  }

  Vec3 actPoint(const Vec3& x_b) const { return R * x_b + p; }
  Vec3 actInvPoint(const Vec3& x_a) const { return R.transpose() * (x_a - p); }

  /// A motion given in b, expressed in a.
  Motion act(const Motion& m) const {
    const Vec3 w = R * m.w;
    return Motion(R * m.v + p.cross(w), w);
  }
  /// A motion given in a, expressed in b.
  Motion actInv(const Motion& m) const {
    return Motion(R.transpose() * (m.v - p.cross(m.w)), R.transpose() * m.w);
  }
  /// A force given in b, expressed in a.
  Force act(const Force& f) const {
    const Vec3 fa = R * f.f;
    return Force(fa, R * f.n + p.cross(fa));
  }
  /// A force given in a, expressed in b.
  Force actInv(const Force& f) const {
    return Force(R.transpose() * f.f, R.transpose() * (f.n - p.cross(f.f)));
  }

  /// The 6x6 motion transform of act (linear first).
  Mat6 toActionMatrix() const {
    Mat6 X;
    X.topLeftCorner<3, 3>() = R;
    X.topRightCorner<3, 3>() = skew(p) * R;
    X.bottomLeftCorner<3, 3>().setZero();
    X.bottomRightCorner<3, 3>() = R;
    return X;
  }
  /// The 6x6 force transform of act (the inverse transpose of toActionMatrix()).
  Mat6 toDualActionMatrix() const {
    Mat6 X;
    X.topLeftCorner<3, 3>() = R;
    X.topRightCorner<3, 3>().setZero();
    X.bottomLeftCorner<3, 3>() = skew(p) * R;
    X.bottomRightCorner<3, 3>() = R;
    return X;
  }

  bool isApprox(const SE3& o, double tol = 1e-12) const {
    return R.isApprox(o.R, tol) && (p - o.p).norm() <= tol * (1.0 + p.norm());
  }
};

}  // namespace idmpc
