#pragma once

#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

/// The variables of one knot of the horizon, as costs and constraints see them. At the
/// terminal knot a, u and f are empty. u has nv entries in the inverse-dynamics formulation
/// (generalized torques of the fully actuated model) and nu (actuated) in the forward one.
struct KnotPoint {
  double t;
  const VectorX& q;  // nq
  const VectorX& v;  // nv
  const VectorX& a;  // nv
  const VectorX& u;
  const VectorX& f;  // stacked contact forces
};

/// A gradient at a knot; q is in tangent coordinates (nv). Terms add into it.
struct KnotGradient {
  VectorX q, v, a, u, f;

  KnotGradient() = default;
  KnotGradient(int nv, int nu, int nf)
      : q(VectorX::Zero(nv)),
        v(VectorX::Zero(nv)),
        a(VectorX::Zero(nv)),
        u(VectorX::Zero(nu)),
        f(VectorX::Zero(nf)) {}
  void setZero() {
    q.setZero();
    v.setZero();
    a.setZero();
    u.setZero();
    f.setZero();
  }
};

}  // namespace idmpc
