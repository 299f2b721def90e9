// Stage i of the multiple-shooting problem linearised for a Newton step (docs/newton.md,
// "Linearisation"): u_i = ID(q_i, v_i, a_i, f_i) - d condensed out of the cost through the
// RNEA derivatives, and the stage's equalities (passive rows (21), Baumgarte's rows (20) or
// a pinned inactive force, user constraints (22)) with their Jacobians in y = [dq, dv, da, df].

#include "idmpc/error.hpp"
#include "idmpc/ocp/stage.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"

namespace idmpc {

void StageLinearization::userConstraintJacobian(const EqualityConstraints& constraints, const KnotPoint& x) {
  const int nv = static_cast<int>(row.q.size()), nu = static_cast<int>(row.u.size());
  const int nf = static_cast<int>(row.f.size());
  int k = 0;
  for (const auto& con : constraints) {
    for (int r = 0; r < con->dim(); ++r, ++k) {
      unit.setZero();
      unit[r] = 1.0;
      row.setZero();
      con->addVjp(x, unit.head(con->dim()), row);
      Jz.block(k, 0, 1, nv) = row.q.transpose();
      Jz.block(k, nv, 1, nv) = row.v.transpose();
      Jz.block(k, 2 * nv, 1, nv) = row.a.transpose();
      Jz.block(k, 3 * nv, 1, nu) = row.u.transpose();
      Jz.block(k, 3 * nv + nu, 1, nf) = row.f.transpose();
    }
  }
}

StageLinearization InverseDynamicsStage::createLinearization() const {
  const int nv = model_.nv;
  return StageLinearization(nv, nv, nc_, linearizationVariables(), linearizationEqualities(), m_,
                            inequalities_.rows());
}

// c = [passive rows (21); per contact Psi (20) if active, else f_c; C (22)], after the
// stage's pass (d.u, d.Psi, d.C).
void InverseDynamicsStage::stageEqualities(const ContactSchedule& schedule, int i, const StageData& d,
                                           Eigen::Ref<VectorX> c) const {
  const int np = layout_.nnu;
  for (int p = 0; p < np; ++p) c[p] = d.u[model_.passive_dofs[p]];
  c.segment(np, nc_) = d.Psi;
  for (int k = 0; k < schedule.numContacts(); ++k) {
    if (schedule.active(i, k)) continue;
    const int o = schedule.offset(k), n = contactDim(contacts_[k].type);
    c.segment(np + o, n) = d.f.segment(o, n);
  }
  c.tail(m_) = d.C;
}

// H, g over y from Hz, g over z = [dq, v, a, u, f] with du = Jid dy:
//   H = Hz_nn + Jid^T (Hz_uu Jid + Hz_un) + Hz_un^T Jid,   g = g_n + Jid^T g_u,
// where n are the columns of z other than u, in the order of y. Hz_uu is symmetric, so the
// products are X + X^T with X = Jid^T (1/2 Hz_uu Jid + Hz_un): one y x y product, not two.
void InverseDynamicsStage::condenseCost(const KnotGradient& gz, StageLinearization& lin) const {
  const int nv = model_.nv, n3 = 3 * nv, nf = nc_, u = n3, f = n3 + nv;
  const MatrixX& Hz = lin.Hz;
  lin.H.topLeftCorner(n3, n3) = Hz.topLeftCorner(n3, n3);
  lin.Hun.leftCols(n3) = Hz.block(u, 0, nv, n3);
  if (nf > 0) {
    lin.H.topRightCorner(n3, nf) = Hz.block(0, f, n3, nf);
    lin.H.bottomLeftCorner(nf, n3) = Hz.block(f, 0, nf, n3);
    lin.H.bottomRightCorner(nf, nf) = Hz.block(f, f, nf, nf);
    lin.Hun.rightCols(nf) = Hz.block(u, f, nv, nf);
  }
  lin.HuJ = lin.Hun;
  lin.HuJ.noalias() += 0.5 * Hz.block(u, u, nv, nv) * lin.Jid;
  lin.X.noalias() = lin.Jid.transpose() * lin.HuJ;
  lin.H += lin.X + lin.X.transpose();
  lin.g.segment(0, nv) = gz.q;
  lin.g.segment(nv, nv) = gz.v;
  lin.g.segment(2 * nv, nv) = gz.a;
  lin.g.tail(nf) = gz.f;
  lin.g.noalias() += lin.Jid.transpose() * gz.u;
}

// The Jacobian of stageEqualities in y.
void InverseDynamicsStage::equalityJacobian(const ContactSchedule& schedule, int i, const KnotPoint& x,
                                            StageWorkspace& w, const StageData& d,
                                            StageLinearization& lin) const {
  const int nv = model_.nv, np = layout_.nnu, n3 = 3 * nv;
  MatrixX& J = lin.Jc;
  J.setZero();
  for (int p = 0; p < np; ++p) J.row(p) = lin.Jid.row(model_.passive_dofs[p]);
  for (int c = 0; c < schedule.numContacts(); ++c) {
    const int k = schedule.offset(c), n = contactDim(contacts_[c].type), r = np + k;
    if (!schedule.active(i, c)) {
      J.block(r, n3 + k, n, n).setIdentity();
      continue;
    }
    contactJacobians(c, k, x.data, d, w);
    if (contacts_[c].type == ContactType::Point) {
      J.block(r, 0, 3, nv) = w.d3c;
      J.block(r, nv, 3, nv) = w.d3d;
      J.block(r, 2 * nv, 3, nv) = w.d3a;
    } else {
      J.block(r, 0, 6, nv) = w.d6c;
      J.block(r, nv, 6, nv) = w.d6d;
      J.block(r, 2 * nv, 6, nv) = w.d6b;
    }
  }
  if (m_ == 0) return;
  // The user constraints' rows over z, then u condensed as for the cost.
  lin.userConstraintJacobian(constraints_, x);
  auto Ju = J.bottomRows(m_);
  Ju.leftCols(n3) = lin.Jz.leftCols(n3);
  Ju.rightCols(nc_) = lin.Jz.rightCols(nc_);
  Ju.noalias() += lin.Jz.middleCols(n3, nv) * lin.Jid;
}

double InverseDynamicsStage::linearize(const ContactSchedule& schedule, int i, const VectorX& q,
                                       const VectorX& v, StageWorkspace& w, StageData& d,
                                       StageLinearization& lin, const InteriorPointTerms& ip,
                                       double dtau) const {
  if (w.world) fail("InverseDynamicsStage::linearize: the workspace has a separate world pass; use createLinearizationWorkspace()");
  const int nv = model_.nv;
  Data& data = w.dynamics;
  const bool touchdown = prepareTouchdowns(schedule, i, dtau, w, d);
  if (nc_ > 0) {
    computeRneaDerivatives(model_, data, q, v, d.a, contacts_, d.f, w.dtau_df);
    lin.Jid.rightCols(nc_) = w.dtau_df;
    for (int c = 0; touchdown && c < schedule.numContacts(); ++c) {
      if (schedule.touchdown(i, c)) lin.Jid.middleCols(3 * nv + schedule.offset(c), 3).setZero();
    }
  } else {
    computeRneaDerivatives(model_, data, q, v, d.a);
  }
  d.u = data.tau;
  if (has_disturbance_) d.u -= disturbance_;
  lin.Jid.leftCols(nv) = data.dtau_dq;
  lin.Jid.middleCols(nv, nv) = data.dtau_dv;
  lin.Jid.middleCols(2 * nv, nv) = data.M;
  const KnotPoint x{d.t, q, v, d.a, d.u, d.f, data};
  d.g.setZero();
  lin.Hz.setZero();
  double L = cost_.linearize(x, d.cost, d.g, lin.Hz);
  if (touchdown) L += touchdownCost(schedule, i, w, &d.g, &lin.Hz);
  if (inequalities_.rows() > 0) {
    // The inequalities over z, their interior-point terms added to the cost's before u is
    // condensed out of both (docs/inequalities.md, "Condensing").
    inequalities_.value(&schedule, i, x, lin.gi);
    inequalities_.jacobian(&schedule, i, x, lin.Gz);
    d.ineq = lin.gi;
    if (ip.slack) lin.addBarrier(inequalities_, *ip.slack, *ip.dual, ip.barrier, d.g);
    lin.condenseInequalities(KnotLayout(nv, nv, nc_).u());
  }
  condenseCost(d.g, lin);
  if (nc_ > 0) contactTerms(schedule, i, VectorX(), w, d, false);
  userConstraints(x, VectorX(), d, false);
  stageEqualities(schedule, i, d, lin.c);
  equalityJacobian(schedule, i, x, w, d, lin);
  if (touchdown) touchdownRows(schedule, i, q, v, dtau, w, d, lin.c, &lin);
  return L;
}

double InverseDynamicsStage::valueAndEqualities(const ContactSchedule& schedule, int i, const VectorX& q,
                                                const VectorX& v, StageWorkspace& w, StageData& d,
                                                Eigen::Ref<VectorX> c, double dtau) const {
  if (w.world) fail("InverseDynamicsStage::valueAndEqualities: the workspace has a separate world pass; use createLinearizationWorkspace()");
  Data& data = w.dynamics;
  const bool touchdown = prepareTouchdowns(schedule, i, dtau, w, d);
  d.u = rnea(model_, data, q, v, d.a, contacts_, d.f);  // with or without forces: fills oMi
  if (has_disturbance_) d.u -= disturbance_;
  if (world_motions_) worldMotionsFromLocal(model_, data);
  const KnotPoint x{d.t, q, v, d.a, d.u, d.f, data};
  double L = cost_.value(x, d.cost);
  if (touchdown) L += touchdownCost(schedule, i, w, nullptr, nullptr);
  if (nc_ > 0) contactTerms(schedule, i, VectorX(), w, d, false);
  userConstraints(x, VectorX(), d, false);
  stageEqualities(schedule, i, d, c);
  if (touchdown) touchdownRows(schedule, i, q, v, dtau, w, d, c, nullptr);
  if (inequalities_.rows() > 0) inequalities_.value(&schedule, i, x, d.ineq);
  return L;
}

StageWorkspace InverseDynamicsStage::createLinearizationWorkspace() const {
  StageWorkspace w(model_, nc_, false);
  if (nc_ > 0) w.touchdown = std::make_unique<TouchdownWorkspace>(model_, nc_);
  return w;
}

}  // namespace idmpc
