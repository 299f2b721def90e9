// Stage i of the forward-dynamics multiple-shooting problem linearised for a Newton step
// (docs/newton.md, "Forward dynamics"): a_i = FD(q_i, v_i, S^T u_i) condensed out of the cost
// and the user constraints through the ABA derivatives, over y = [dq, dv, du].

#include "idmpc/error.hpp"
#include "idmpc/ocp/stage.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"

namespace idmpc {

StageLinearization ForwardDynamicsStage::createLinearization() const {
  return StageLinearization(model_.nv, nu_, 0, linearizationVariables(), m_, m_, inequalities_.rows());
}

void ForwardDynamicsStage::setTorque(StageData& d) const {
  d.tau.setZero();
  for (int k = 0; k < nu_; ++k) d.tau[model_.actuated_dofs[k]] = d.u[k];
}

// The user constraints' Jacobian over z = [dq, v, a, u], then a condensed:
// J_y = J_n + J_a Jid, n the columns of z other than a.
void ForwardDynamicsStage::constraintJacobian(const KnotPoint& x, StageLinearization& lin) const {
  const int nv = model_.nv, n2 = 2 * nv;
  lin.userConstraintJacobian(constraints_, x);
  lin.Jc.leftCols(n2) = lin.Jz.leftCols(n2);
  lin.Jc.rightCols(nu_) = lin.Jz.rightCols(nu_);
  lin.Jc.noalias() += lin.Jz.middleCols(n2, nv) * lin.Jid;
}

double ForwardDynamicsStage::linearize(const VectorX& q, const VectorX& v, const Weight& acceleration_weight,
                                       StageWorkspace& w, StageData& d, StageLinearization& lin,
                                       const InteriorPointTerms& ip) const {
  const int nv = model_.nv, n2 = 2 * nv, nu = nu_, ua = 3 * nv;
  Data& data = w.dynamics;
  setTorque(d);
  computeAbaDerivatives(model_, data, q, v, d.tau);
  d.a = data.ddq;
  lin.Jid.leftCols(nv) = data.ddq_dq;
  lin.Jid.middleCols(nv, nv) = data.ddq_dv;
  for (int k = 0; k < nu; ++k) lin.Jid.col(n2 + k) = data.Minv.col(model_.actuated_dofs[k]);
  if (kinematics_) computeKinematicsWorld(model_, *w.world, q, v, d.a);
  const KnotPoint x = d.point(q, v, w);
  d.g.setZero();
  MatrixX& Hz = lin.Hz;
  Hz.setZero();
  double L = cost_.linearize(x, d.cost, d.g, Hz);
  if (acceleration_weight.size() != 0) {  // eq. (40) as 1/2 a^T Q_a a, a = FD
    acceleration_weight.addTo(Hz.block(n2, n2, nv, nv), 1.0);
    acceleration_weight.apply(d.a, w.beta);
    d.g.a += w.beta;
    L += acceleration_weight.halfQuadratic(d.a);
  }
  if (inequalities_.rows() > 0) {  // as in the ID stage, with a the condensed block
    inequalities_.value(nullptr, 0, x, lin.gi);
    inequalities_.jacobian(nullptr, 0, x, lin.Gz);
    d.ineq = lin.gi;
    if (ip.slack) lin.addBarrier(inequalities_, *ip.slack, *ip.dual, ip.barrier, d.g);
    lin.condenseInequalities(KnotLayout(nv, nu, 0).a());
  }
  // H = Hz_nn + Jid^T (Hz_aa Jid + Hz_an) + Hz_an^T Jid and g = g_n + Jid^T g_a, n the
  // columns of z other than a, in the order of y = [dq, dv, du]; the products as X + X^T,
  // X = Jid^T (1/2 Hz_aa Jid + Hz_an), as the ID stage forms them.
  lin.H.topLeftCorner(n2, n2) = Hz.topLeftCorner(n2, n2);
  lin.H.topRightCorner(n2, nu) = Hz.block(0, ua, n2, nu);
  lin.H.bottomLeftCorner(nu, n2) = Hz.block(ua, 0, nu, n2);
  lin.H.bottomRightCorner(nu, nu) = Hz.block(ua, ua, nu, nu);
  lin.Hun.leftCols(n2) = Hz.block(n2, 0, nv, n2);
  lin.Hun.rightCols(nu) = Hz.block(n2, ua, nv, nu);
  lin.HuJ = lin.Hun;
  lin.HuJ.noalias() += 0.5 * Hz.block(n2, n2, nv, nv) * lin.Jid;
  lin.X.noalias() = lin.Jid.transpose() * lin.HuJ;
  lin.H += lin.X + lin.X.transpose();
  lin.g.head(nv) = d.g.q;
  lin.g.segment(nv, nv) = d.g.v;
  lin.g.tail(nu) = d.g.u;
  lin.g.noalias() += lin.Jid.transpose() * d.g.a;
  int k = 0;
  for (const auto& c : constraints_) {
    c->value(x, lin.c.segment(k, c->dim()));
    k += c->dim();
  }
  if (m_ > 0) constraintJacobian(x, lin);
  return L;
}

double ForwardDynamicsStage::valueAndEqualities(const VectorX& q, const VectorX& v,
                                                const Weight& acceleration_weight, StageWorkspace& w,
                                                StageData& d, Eigen::Ref<VectorX> c) const {
  setTorque(d);
  d.a = aba(model_, w.dynamics, q, v, d.tau);
  if (kinematics_) computeKinematicsWorld(model_, *w.world, q, v, d.a);
  const KnotPoint x = d.point(q, v, w);
  double L = cost_.value(x, d.cost);
  if (acceleration_weight.size() != 0) L += acceleration_weight.halfQuadratic(d.a);
  int k = 0;
  for (const auto& con : constraints_) {
    con->value(x, c.segment(k, con->dim()));
    k += con->dim();
  }
  if (inequalities_.rows() > 0) inequalities_.value(nullptr, 0, x, d.ineq);
  return L;
}

}  // namespace idmpc
