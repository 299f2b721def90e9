#pragma once

#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

/// A spatial motion vector (twist or spatial acceleration) expressed in some frame:
/// linear part `v` (velocity of the point at the frame origin) and angular part `w`.
struct Motion {
  Vec3 v = Vec3::Zero();
  Vec3 w = Vec3::Zero();

  Motion() = default;
  Motion(const Vec3& linear, const Vec3& angular) : v(linear), w(angular) {}
  explicit Motion(const Vec6& m) : v(m.head<3>()), w(m.tail<3>()) {}

  static Motion Zero() { return Motion(); }
  Vec6 toVector() const {
    Vec6 m;
    m << v, w;
    return m;
  }
  void setZero() {
    v.setZero();
    w.setZero();
  }

  Motion operator+(const Motion& o) const { return Motion(v + o.v, w + o.w); }
  Motion operator-(const Motion& o) const { return Motion(v - o.v, w - o.w); }
  Motion operator-() const { return Motion(-v, -w); }
  Motion operator*(double s) const { return Motion(v * s, w * s); }
  Motion& operator+=(const Motion& o) {
    v += o.v;
    w += o.w;
    return *this;
  }
  Motion& operator-=(const Motion& o) {
    v -= o.v;
    w -= o.w;
    return *this;
  }

  /// Motion cross product this x m (the action of ad_this on m).
  Motion cross(const Motion& m) const { return Motion(w.cross(m.v) + v.cross(m.w), w.cross(m.w)); }
};

}  // namespace idmpc
