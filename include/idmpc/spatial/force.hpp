#pragma once

#include "idmpc/spatial/fwd.hpp"
#include "idmpc/spatial/motion.hpp"

namespace idmpc {

/// A spatial force vector (wrench or momentum) expressed in some frame: linear part `f`
/// (the force) and angular part `n` (the moment about the frame origin).
struct Force {
  Vec3 f = Vec3::Zero();
  Vec3 n = Vec3::Zero();

  Force() = default;
  Force(const Vec3& linear, const Vec3& angular) : f(linear), n(angular) {}
  explicit Force(const Vec6& m) : f(m.head<3>()), n(m.tail<3>()) {}

  static Force Zero() { return Force(); }
  Vec6 toVector() const {
    Vec6 m;
    m << f, n;
    return m;
  }
  void setZero() {
    f.setZero();
    n.setZero();
  }

  Force operator+(const Force& o) const { return Force(f + o.f, n + o.n); }
  Force operator-(const Force& o) const { return Force(f - o.f, n - o.n); }
  Force operator-() const { return Force(-f, -n); }
  Force operator*(double s) const { return Force(f * s, n * s); }
  Force& operator+=(const Force& o) {
    f += o.f;
    n += o.n;
    return *this;
  }
  Force& operator-=(const Force& o) {
    f -= o.f;
    n -= o.n;
    return *this;
  }

  /// Power pairing <m, f>.
  double dot(const Motion& m) const { return f.dot(m.v) + n.dot(m.w); }
};

/// Dual cross product m x* f (the action of -ad_m^T on f).
inline Force crossDual(const Motion& m, const Force& f) {
  return Force(m.w.cross(f.f), m.w.cross(f.n) + m.v.cross(f.f));
}

/// The 6x6 matrix of m x (.) (linear first).
inline Mat6 motionCrossMatrix(const Motion& m) {
  Mat6 X = Mat6::Zero();
  X.topLeftCorner<3, 3>() = skew(m.w);
  X.topRightCorner<3, 3>() = skew(m.v);
  X.bottomRightCorner<3, 3>() = skew(m.w);
  return X;
}

/// The 6x6 matrix of m x* (.) = -(m x)^T.
inline Mat6 forceCrossMatrix(const Motion& m) {
  Mat6 X = Mat6::Zero();
  X.topLeftCorner<3, 3>() = skew(m.w);
  X.bottomLeftCorner<3, 3>() = skew(m.v);
  X.bottomRightCorner<3, 3>() = skew(m.w);
  return X;
}

}  // namespace idmpc
