// The touch-down constraint of a landing foot (docs/walking.md, "The touch-down constraint").
// A point contact inactive at stage i and active at stage i + 1 must reach knot i + 1 at rest:
// pdot_c(q_{i+1}, v_{i+1}) = 0, a pure-state equality of knot i + 1. With the state equation
// q_{i+1} = q_i (+) dtau v_i, v_{i+1} = v_i + dtau a_i it is a function of stage i's own
// variables,
//   r(q, v, a) = pdot_c(q (+) dtau v, v + dtau a),
// whose Jacobian has dtau J_c in its a columns: of full row rank in stage i's w = (a, f), so
// the Riccati recursion eliminates it with the stage's other equalities, O(N) as before. It
// takes the three rows that pinned the inactive slot's f_c, which then enters neither RNEA
// nor the cost terms and is held at zero by 1/2 |f_c|^2 instead: the stage keeps its number
// of equalities and the Riccati recursion its sizes.

#include "idmpc/error.hpp"
#include "idmpc/ocp/stage.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"

namespace idmpc {

TouchdownWorkspace::TouchdownWorkspace(const Model& model, int nf)
    : data(model),
      q_next(VectorX::Zero(model.nq)),
      v_next(VectorX::Zero(model.nv)),
      zero(VectorX::Zero(model.nv)),
      f(VectorX::Zero(nf)),
      Jq(MatrixX::Zero(model.nv, model.nv)),
      Jv(MatrixX::Zero(model.nv, model.nv)),
      dp(Matrix3X::Zero(3, model.nv)),
      dpdot(Matrix3X::Zero(3, model.nv)),
      dpddot_dq(Matrix3X::Zero(3, model.nv)),
      dpddot_dv(Matrix3X::Zero(3, model.nv)) {}

// Keeps the iterate's forces and zeroes the touch-down slots' (their f_c acts on nothing).
// Returns whether stage i has a touch-down.
bool InverseDynamicsStage::prepareTouchdowns(const ContactSchedule& schedule, int i, double dtau,
                                             StageWorkspace& w, StageData& d) const {
  if (!schedule.touchdownConstraints()) return false;
  bool any = false;
  for (int c = 0; c < schedule.numContacts(); ++c) {
    if (!schedule.touchdown(i, c)) continue;
    if (!any) {
      if (!w.touchdown) fail("InverseDynamicsStage: touch-down at stage ", i, " needs a workspace of createLinearizationWorkspace()");
      if (!(dtau > 0.0)) fail("InverseDynamicsStage: touch-down at stage ", i, " needs the stage length dtau > 0, got ", dtau);
      w.touchdown->f = d.f;
      any = true;
    }
    d.f.segment<3>(schedule.offset(c)).setZero();
  }
  return any;
}

// 1/2 |f_c|^2 over the touch-down slots at the iterate's f_c; with g and Hz, the cost terms'
// entries of those slots replaced by its gradient and Hessian.
double InverseDynamicsStage::touchdownCost(const ContactSchedule& schedule, int i, const StageWorkspace& w,
                                           KnotGradient* g, MatrixX* Hz) const {
  const int f0 = KnotLayout(model_.nv, model_.nv, nc_).f();
  double L = 0.0;
  for (int c = 0; c < schedule.numContacts(); ++c) {
    if (!schedule.touchdown(i, c)) continue;
    const int o = schedule.offset(c);
    const auto fc = w.touchdown->f.segment<3>(o);
    L += 0.5 * fc.squaredNorm();
    if (g) g->f.segment<3>(o) = fc;
    if (Hz) {
      Hz->middleRows(f0 + o, 3).setZero();
      Hz->middleCols(f0 + o, 3).setZero();
      Hz->block<3, 3>(f0 + o, f0 + o).setIdentity();
    }
  }
  return L;
}

// The rows r of each touch-down slot into c and, with lin, their Jacobian in y = [dq, dv, da,
// df] into lin->Jc (the slot's df columns cleared):
//   dr/ddq = pdot_q Jq,   dr/ddv = pdot_q dtau Jv + J,   dr/dda = dtau J,
// with J and pdot_q at the next knot and Jq, Jv the Jacobians of q (+) dtau v.
void InverseDynamicsStage::touchdownRows(const ContactSchedule& schedule, int i, const VectorX& q,
                                         const VectorX& v, double dtau, StageWorkspace& w, const StageData& d,
                                         Eigen::Ref<VectorX> c, StageLinearization* lin) const {
  const int nv = model_.nv, np = layout_.nnu;
  TouchdownWorkspace& t = *w.touchdown;
  t.v_next = dtau * v;
  integrate(model_, q, t.v_next, t.q_next);
  if (lin) {
    dIntegrateDq(model_, q, t.v_next, t.Jq);
    dIntegrateDv(model_, q, t.v_next, t.Jv);
  }
  t.v_next = v + dtau * d.a;
  computeKinematicsWorld(model_, t.data, t.q_next, t.v_next, t.zero);
  for (int k = 0; k < schedule.numContacts(); ++k) {
    if (!schedule.touchdown(i, k)) continue;
    const int o = schedule.offset(k), r = np + o, frame = contacts_[static_cast<size_t>(k)].frame;
    c.segment<3>(r) = framePointVelocity(model_, t.data, frame);
    if (!lin) continue;
    framePointDerivatives(model_, t.data, frame, t.dp, t.dpdot, t.dpddot_dq, t.dpddot_dv);
    MatrixX& J = lin->Jc;
    J.middleRows(r, 3).setZero();
    J.block(r, 0, 3, nv).noalias() = t.dpdot * t.Jq;
    J.block(r, nv, 3, nv) = t.dp;
    J.block(r, nv, 3, nv).noalias() += dtau * t.dpdot * t.Jv;
    J.block(r, 2 * nv, 3, nv) = dtau * t.dp;
  }
}

}  // namespace idmpc
