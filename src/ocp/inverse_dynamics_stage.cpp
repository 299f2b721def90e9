// The stage of the inverse-dynamics formulation: u_i by RNEA, the costs and constraints on
// the stage's pass, Baumgarte's contact terms (20) with (12), and the rows (28), (30), (20),
// (21), (22) of docs/optimality_conditions.md.

#include <cmath>

#include "idmpc/error.hpp"
#include "idmpc/ocp/stage.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"
#include "idmpc/spatial/lie.hpp"

namespace idmpc {

InverseDynamicsStage::InverseDynamicsStage(const Model& model, CostSum cost,
                                           EqualityConstraints constraints,
                                           std::vector<FrameForce> contacts, Baumgarte baumgarte,
                                           DerivativeMode mode, InequalityConstraints inequalities,
                                           RelaxedBarrier barrier)
    : model_(model),
      cost_(std::move(cost)),
      constraints_(std::move(constraints)),
      contacts_(std::move(contacts)),
      inequalities_(std::move(inequalities), model, model.nv, contacts_, "InverseDynamicsOcp"),
      barrier_(barrier),
      baumgarte_(baumgarte),
      mode_(mode) {
  barrier_.check("InverseDynamicsOcp");
  const Baumgarte& b = baumgarte_;
  if (!(b.k_v >= 0.0) || !(b.k_q >= 0.0) || !std::isfinite(b.k_v) || !std::isfinite(b.k_q)) {
    fail("InverseDynamicsOcp: Baumgarte gains must be finite and non-negative (k_v = ", b.k_v,
         ", k_q = ", b.k_q, ")");
  }
  nc_ = totalDim(contacts_);
  bool surface_contact = false;
  for (const FrameForce& c : contacts_) surface_contact = surface_contact || c.type == ContactType::Surface;
  for (const auto& c : constraints_) {
    if (!c) fail("InverseDynamicsOcp: a user constraint is null");
    m_ += c->dim();
  }
  layout_.na = model.nv;
  layout_.nf = nc_;
  layout_.neta = nc_;
  layout_.nnu = model.npassive();
  layout_.nmu = m_;
  layout_.a = 0;
  layout_.f = layout_.a + layout_.na;
  layout_.eta = layout_.f + layout_.nf;
  layout_.nu = layout_.eta + layout_.neta;
  layout_.mu = layout_.nu + layout_.nnu;
  layout_.size = layout_.mu + layout_.nmu;
  cost_.check(model, model.nv, nc_, false);
  // What the stage's pass must provide: world motions for the contacts and kinematic costs
  // (rnea's local pass converted, worldMotionsFromLocal), and the world pass's per-dof columns
  // for a surface contact's or a term's derivatives (a separate Data, so that the RNEA pass
  // stays for its vector-Jacobian product). The full-matrix mode's pass is a world pass.
  const ResidualReads reads = cost_.reads();
  world_motions_ = nc_ > 0 || reads.kinematics;
  world_pass_ = mode_ == DerivativeMode::VectorJacobian && (surface_contact || reads.kinematic_columns);
  disturbance_ = VectorX::Zero(model.nv);
}

StageData InverseDynamicsStage::createData() const {
  return StageData(model_, model_.nv, nc_, m_, cost_, inequalities_.rows());
}

StageWorkspace InverseDynamicsStage::createWorkspace() const { return StageWorkspace(model_, nc_, world_pass_); }

void InverseDynamicsStage::setDisturbance(const VectorX& d) {
  if (d.size() != model_.nv || !d.allFinite()) {
    fail("InverseDynamicsOcp::setDisturbance: need ", model_.nv, " finite entries, got ", d.size());
  }
  disturbance_ = d;
  has_disturbance_ = !d.isZero(0.0);
}

void InverseDynamicsStage::loadVariables(const ContactSchedule& schedule, int i,
                                         const Eigen::Ref<const VectorX>& Ui, StageData& d) const {
  d.a = Ui.segment(layout_.a, layout_.na);
  d.f = Ui.segment(layout_.f, layout_.nf);
  // An inactive contact applies no force: its slot of f is zero for RNEA and the costs.
  for (int c = 0; c < schedule.numContacts(); ++c) {
    if (!schedule.active(i, c)) d.f.segment(schedule.offset(c), contactDim(contacts_[c].type)).setZero();
  }
}

// u_i = ID(q_i, v_i, a_i, f_i) - d, keeping the pass the products read.
void InverseDynamicsStage::inverseDynamics(const VectorX& q, const VectorX& v, StageWorkspace& w,
                                           StageData& d) const {
  Data& data = w.dynamics;
  if (mode_ == DerivativeMode::FullMatrix) {
    if (nc_ > 0) {
      computeRneaDerivatives(model_, data, q, v, d.a, contacts_, d.f, w.dtau_df);
    } else {
      computeRneaDerivatives(model_, data, q, v, d.a);
    }
    d.u = data.tau;
  } else if (world_motions_) {
    d.u = rnea(model_, data, q, v, d.a, contacts_, d.f);  // fills oMi, even without forces
  } else {
    d.u = rnea(model_, data, q, v, d.a);
  }
  if (has_disturbance_) d.u -= disturbance_;  // u = ID - d: see setDisturbance
}

// The world kinematics the costs and contacts read (KnotPoint::data, StageData::kinematics).
void InverseDynamicsStage::kinematicsPass(const VectorX& q, const VectorX& v, StageWorkspace& w,
                                          const StageData& d) const {
  if (mode_ == DerivativeMode::FullMatrix) return;  // computeRneaDerivatives: a world pass
  if (world_pass_) {
    computeKinematicsWorld(model_, *w.world, q, v, d.a);
  } else if (world_motions_) {
    worldMotionsFromLocal(model_, w.dynamics);
  }
}

void InverseDynamicsStage::userConstraints(const KnotPoint& x, const Eigen::Ref<const VectorX>& Ui,
                                           StageData& d, bool products) const {
  int k = 0;
  for (const auto& c : constraints_) {
    const int n = c->dim();
    c->value(x, d.C.segment(k, n));
    if (products) c->addVjp(x, Ui.segment(layout_.mu + k, n), d.g);
    k += n;
  }
}

// g += ID_x^T beta with beta_i = L_u + Sbar nu_i + C_u^T mu_i (29) (g.u holds L_u + C_u^T mu_i).
void InverseDynamicsStage::idProducts(const VectorX& v, const Eigen::Ref<const VectorX>& Ui,
                                      StageWorkspace& w, StageData& d) const {
  Data& data = w.dynamics;
  KnotGradient& g = d.g;
  VectorX& beta = w.beta;
  beta = g.u;
  for (int p = 0; p < layout_.nnu; ++p) beta[model_.passive_dofs[p]] += Ui[layout_.nu + p];
  if (mode_ == DerivativeMode::FullMatrix) {
    g.q.noalias() += data.dtau_dq.transpose() * beta;
    g.v.noalias() += data.dtau_dv.transpose() * beta;
    g.a.noalias() += data.M.transpose() * beta;
    if (nc_ > 0) g.f.noalias() += w.dtau_df.transpose() * beta;
    return;
  }
  if (nc_ > 0) {
    rneaVjp(model_, data, v, d.a, contacts_, d.f, beta, data.vjp_dq, data.vjp_dv, data.vjp_da, w.tmp_f);
    g.f += w.tmp_f;
  } else {
    rneaVjp(model_, data, v, d.a, beta, data.vjp_dq, data.vjp_dv, data.vjp_da);
  }
  g.q += data.vjp_dq;
  g.v += data.vjp_dv;
  g.a += data.vjp_da;
}

// Baumgarte's stabilised contact constraint (20) with (12) of the active contact c, whose
// slots start at k: psi and Psi from the world kinematics.
void InverseDynamicsStage::contactValue(const ContactSchedule& schedule, int i, int c, int k,
                                        const Data& data, StageData& d) const {
  const double kv = baumgarte_.k_v, kq = baumgarte_.k_q;
  const int frame = contacts_[c].frame;
  if (contacts_[c].type == ContactType::Point) {
    const Vec3 psi = framePointPosition(model_, data, frame) - schedule.pointReference(i, c);
    d.psi.segment<3>(k) = psi;
    d.Psi.segment<3>(k) = framePointAcceleration(model_, data, frame) +
                          kv * framePointVelocity(model_, data, frame) + kq * psi;
  } else {
    const Frame& fr = model_.frames[frame];
    const SE3 oMf = data.oMi[fr.body] * fr.placement;
    const Vec6 psi6 = log6(schedule.surfaceReference(i, c).actInv(oMf)).toVector();
    d.psi.segment<6>(k) = psi6;
    d.Psi.segment<6>(k) = frameSurfaceAcceleration(model_, data, frame).toVector() +
                          kv * frameSurfaceVelocity(model_, data, frame).toVector() + kq * psi6;
  }
}

// The Jacobians of Psi for the active contact c (slots from k), after contactValue:
// Psi_q, Psi_v, Psi_a in w.d3c, w.d3d, w.d3a (point) or w.d6c, w.d6d, w.d6b (surface).
void InverseDynamicsStage::contactJacobians(int c, int k, const Data& data, const StageData& d,
                                            StageWorkspace& w) const {
  const double kv = baumgarte_.k_v, kq = baumgarte_.k_q;
  const int frame = contacts_[c].frame;
  if (contacts_[c].type == ContactType::Point) {
    framePointDerivatives(model_, data, frame, w.d3a, w.d3b, w.d3c, w.d3d);
    // Psi_q = k_q dp + k_v dpdot + dpddot, Psi_v = k_v dp + dpddot_v, Psi_a = dp.
    w.d3c += kq * w.d3a + kv * w.d3b;
    w.d3d += kv * w.d3a;
  } else {
    frameSurfaceDerivatives(model_, data, frame, w.d6a, w.d6b, w.d6c, w.d6d);
    // d psi / dq = Jlog6(psi) J_local, and w.d6b is J_local.
    w.Jl.noalias() = Jlog6(Vec6(d.psi.segment<6>(k))) * w.d6b;
    w.d6c += kq * w.Jl + kv * w.d6a;
    w.d6d += kv * w.d6b;
  }
}

// Psi_i and psi_i of every declared contact (an inactive one's slots zero) and, with
// products, eta_i^T dPsi/dx into g.
void InverseDynamicsStage::contactTerms(const ContactSchedule& schedule, int i,
                                        const Eigen::Ref<const VectorX>& Ui, StageWorkspace& w,
                                        StageData& d, bool products) const {
  const Data& data = w.kinematics();
  const double kv = baumgarte_.k_v, kq = baumgarte_.k_q;
  KnotGradient& g = d.g;
  int k = 0;
  for (int c = 0; c < static_cast<int>(contacts_.size()); ++c) {
    const int frame = contacts_[c].frame, n = contactDim(contacts_[c].type);
    if (!schedule.active(i, c)) {
      d.psi.segment(k, n).setZero();
      d.Psi.segment(k, n).setZero();
      k += n;
      continue;
    }
    contactValue(schedule, i, c, k, data, d);
    if (products && mode_ == DerivativeMode::VectorJacobian) {
      if (contacts_[c].type == ContactType::Point) {
        framePointVjp(model_, data, frame, Ui.segment<3>(layout_.eta + k), kq, kv, 1.0, g.q, g.v, g.a);
      } else {
        const Vec6 eta = Ui.segment<6>(layout_.eta + k);
        frameSurfaceVjp(model_, data, frame, eta, 0.0, kv, 1.0, g.q, g.v, g.a);
        const Vec6 eta_pos = kq * (Jlog6(Vec6(d.psi.segment<6>(k))).transpose() * eta);
        frameSurfaceVjp(model_, data, frame, eta_pos, 1.0, 0.0, 0.0, g.q, g.v, g.a);
      }
    } else if (products) {
      contactJacobians(c, k, data, d, w);
      const auto eta = Ui.segment(layout_.eta + k, n);
      if (contacts_[c].type == ContactType::Point) {
        g.q.noalias() += w.d3c.transpose() * eta;
        g.v.noalias() += w.d3d.transpose() * eta;
        g.a.noalias() += w.d3a.transpose() * eta;
      } else {
        g.q.noalias() += w.d6c.transpose() * eta;
        g.v.noalias() += w.d6d.transpose() * eta;
        g.a.noalias() += w.d6b.transpose() * eta;
      }
    }
    k += n;
  }
}

void InverseDynamicsStage::evaluate(const ContactSchedule& schedule, int i, const VectorX& q,
                                    const VectorX& v, const Eigen::Ref<const VectorX>& Ui,
                                    StageWorkspace& w, StageData& d) const {
  d.g.setZero();
  inverseDynamics(q, v, w, d);
  kinematicsPass(q, v, w, d);
  const KnotPoint x = d.point(q, v, w);
  cost_.addGradient(x, d.cost, d.g);
  userConstraints(x, Ui, d, true);
  // The relaxed barrier's gradient (docs/inequalities.md, "C/GMRES: relaxed barrier") before
  // beta: its u block joins L_u in g.u, which (29) carries through ID_x^T like the torque
  // cost's gradient.
  addRelaxedBarrierGradient(inequalities_, barrier_, &schedule, i, x, d);
  idProducts(v, Ui, w, d);
  if (nc_ > 0) contactTerms(schedule, i, Ui, w, d, true);
}

double InverseDynamicsStage::augmentedCost(const ContactSchedule& schedule, int i, const VectorX& q,
                                           const VectorX& v, const Eigen::Ref<const VectorX>& Ui,
                                           StageWorkspace& w, StageData& d) const {
  inverseDynamics(q, v, w, d);
  kinematicsPass(q, v, w, d);
  const KnotPoint x = d.point(q, v, w);
  double J = cost_.value(x, d.cost) + relaxedBarrierValue(inequalities_, barrier_, &schedule, i, x, d);
  if (nc_ > 0) {
    contactTerms(schedule, i, Ui, w, d, false);
    J += Ui.segment(layout_.eta, layout_.neta).dot(d.Psi);  // zero on inactive slots
    // The inactive slots' rows f_c and eta_c are the gradient of this term.
    for (int c = 0; c < schedule.numContacts(); ++c) {
      if (schedule.active(i, c)) continue;
      const int o = schedule.offset(c), n = contactDim(contacts_[c].type);
      J += 0.5 * (Ui.segment(layout_.f + o, n).squaredNorm() + Ui.segment(layout_.eta + o, n).squaredNorm());
    }
  }
  for (int p = 0; p < layout_.nnu; ++p) J += Ui[layout_.nu + p] * d.u[model_.passive_dofs[p]];
  userConstraints(x, Ui, d, false);
  return J + Ui.segment(layout_.mu, layout_.nmu).dot(d.C);
}

void InverseDynamicsStage::accelerationRows(const StageData& d, const VectorX& gamma_next,
                                            Eigen::Ref<VectorX> F) const {
  F = d.g.a + gamma_next;
}

void InverseDynamicsStage::forceRows(const ContactSchedule& schedule, int i, const StageData& d,
                                     const Eigen::Ref<const VectorX>& Ui, Eigen::Ref<VectorX> F) const {
  F = d.g.f;
  for (int c = 0; c < schedule.numContacts(); ++c) {
    if (schedule.active(i, c)) continue;
    const int o = schedule.offset(c), n = contactDim(contacts_[c].type);
    F.segment(o, n) = Ui.segment(layout_.f + o, n);  // pins f_c to zero
  }
}

void InverseDynamicsStage::baumgarteRows(const ContactSchedule& schedule, int i, const StageData& d,
                                         const Eigen::Ref<const VectorX>& Ui,
                                         Eigen::Ref<VectorX> F) const {
  F = d.Psi;
  for (int c = 0; c < schedule.numContacts(); ++c) {
    if (schedule.active(i, c)) continue;
    const int o = schedule.offset(c), n = contactDim(contacts_[c].type);
    F.segment(o, n) = Ui.segment(layout_.eta + o, n);  // pins eta_c to zero
  }
}

void InverseDynamicsStage::passiveRows(const StageData& d, Eigen::Ref<VectorX> F) const {
  for (int p = 0; p < layout_.nnu; ++p) F[p] = d.u[model_.passive_dofs[p]];
}

void InverseDynamicsStage::rows(const ContactSchedule& schedule, int i, const StageData& d,
                                const VectorX& gamma_next, const Eigen::Ref<const VectorX>& Ui,
                                Eigen::Ref<VectorX> Fi) const {
  const StageLayout& L = layout_;
  accelerationRows(d, gamma_next, Fi.segment(L.a, L.na));
  forceRows(schedule, i, d, Ui, Fi.segment(L.f, L.nf));
  baumgarteRows(schedule, i, d, Ui, Fi.segment(L.eta, L.neta));
  passiveRows(d, Fi.segment(L.nu, L.nnu));
  constraintRows(d, Fi.segment(L.mu, L.nmu));
}

void InverseDynamicsStage::torque(const Eigen::Ref<const VectorX>& q, const Eigen::Ref<const VectorX>& v,
                                  StageWorkspace& w, const StageData& d, VectorX& tau) const {
  tau = nc_ > 0 ? rnea(model_, w.dynamics, q, v, d.a, contacts_, d.f) : rnea(model_, w.dynamics, q, v, d.a);
  if (has_disturbance_) tau -= disturbance_;
}

}  // namespace idmpc
