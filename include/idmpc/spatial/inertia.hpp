#pragma once

#include "idmpc/spatial/force.hpp"
#include "idmpc/spatial/fwd.hpp"
#include "idmpc/spatial/motion.hpp"
#include "idmpc/spatial/se3.hpp"

namespace idmpc {

/// The spatial inertia of a rigid body expressed in a frame: mass `m`, first moment
/// `h = m c` (c: centre of mass in the frame) and rotational inertia `I` about the frame
/// origin. This parametrisation makes the sum of two inertias a plain sum.
struct Inertia {
  double m = 0.0;
  Vec3 h = Vec3::Zero();
  Mat3 I = Mat3::Zero();

  Inertia() = default;
  Inertia(double mass, const Vec3& first_moment, const Mat3& inertia_origin)
      : m(mass), h(first_moment), I(inertia_origin) {}

  static Inertia Zero() { return Inertia(); }
  /// From mass, centre of mass and rotational inertia about the centre of mass.
  static Inertia FromMassComInertia(double mass, const Vec3& com, const Mat3& inertia_com) {
    const Mat3 C = skew(com);
    return Inertia(mass, mass * com, inertia_com - mass * C * C);
  }

  Vec3 com() const { return m > 0.0 ? Vec3(h / m) : Vec3(Vec3::Zero()); }
  /// Rotational inertia about the centre of mass.
  Mat3 inertiaAboutCom() const {
    if (m <= 0.0) return I;
    const Mat3 H = skew(h);
    return I + H * H / m;
  }

  Inertia operator+(const Inertia& o) const { return Inertia(m + o.m, h + o.h, I + o.I); }
  Inertia& operator+=(const Inertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }

  /// The spatial momentum of the motion v (expressed in the same frame).
  Force operator*(const Motion& v) const {
    return Force(m * v.v - h.cross(v.w), I * v.w + h.cross(v.v));
  }

  /// The 6x6 matrix (linear first): [[m E, -[h]x], [[h]x, I]].
  Mat6 matrix() const {
    Mat6 M;
    const Mat3 H = skew(h);
    M.topLeftCorner<3, 3>() = m * Mat3::Identity();
    M.topRightCorner<3, 3>() = -H;
    M.bottomLeftCorner<3, 3>() = H;
    M.bottomRightCorner<3, 3>() = I;
    return M;
  }

  /// This inertia, given in frame b, expressed in frame a (aMb).
  Inertia transformedBy(const SE3& aMb) const {
    const Vec3 Rh = aMb.R * h;
    const Vec3& p = aMb.p;
    // Parallel-axis change of reference point from b's origin to a's origin:
    //   I_a = R I R^T - [p]x[Rh]x - [Rh]x[p]x - m [p]x^2, with
    //   [p]x[h]x + [h]x[p]x = p h^T + h p^T - 2 (p.h) E and [p]x^2 = p p^T - |p|^2 E.
    Mat3 Ia = aMb.R * I * aMb.R.transpose();
    Ia.noalias() -= p * Rh.transpose() + Rh * p.transpose() + m * (p * p.transpose());
    Ia.diagonal().array() += 2.0 * p.dot(Rh) + m * p.squaredNorm();
    return Inertia(m, Rh + m * p, Ia);
  }
};

}  // namespace idmpc
