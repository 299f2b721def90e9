#pragma once

#include "idmpc/rbd/data.hpp"
#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

/// The variables of one knot of the horizon and what its stage computed, as costs and
/// constraints see them. At the terminal knot a is zero and u, f are empty. u has nv entries
/// in the inverse-dynamics formulation (generalized torques of the fully actuated model) and
/// nu (actuated) in the forward one.
///
/// `data` is the stage's rigid-body pass at (q, v, a, f) (docs/stage_model.md, stage data):
/// it holds the body placements oMi, the world motions ov, oa and the joint Jacobian J when
/// some term of the stage reads kinematics (Residual::reads), and also the world pass's
/// per-dof columns when a term asks for them. A term reads it instead of running its own pass.
struct KnotPoint {
  double t;
  const VectorX& q;  // nq
  const VectorX& v;  // nv
  const VectorX& a;  // nv
  const VectorX& u;
  const VectorX& f;  // stacked contact forces
  const Data& data;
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

/// The columns of a Jacobian (and the rows and columns of a Hessian) at a knot:
/// z = [dq (nv, tangent), v (nv), a (nv), u (nu), f (nf)].
struct KnotLayout {
  int nv = 0, nu = 0, nf = 0;

  KnotLayout() = default;
  KnotLayout(int nv_, int nu_, int nf_) : nv(nv_), nu(nu_), nf(nf_) {}
  int q() const { return 0; }
  int v() const { return nv; }
  int a() const { return 2 * nv; }
  int u() const { return 3 * nv; }
  int f() const { return 3 * nv + nu; }
  int size() const { return 3 * nv + nu + nf; }
};

}  // namespace idmpc
