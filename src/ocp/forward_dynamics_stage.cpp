// The stage data, the stage of the forward-dynamics formulation (the paper's Appendix B) and
// the terminal knot.

#include "idmpc/error.hpp"
#include "idmpc/ocp/horizon.hpp"
#include "idmpc/ocp/stage.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"

namespace idmpc {

StageWorkspace::StageWorkspace(const Model& model, int nf, bool world_pass)
    : dynamics(model),
      world(world_pass ? std::make_unique<Data>(model) : nullptr),
      beta(VectorX::Zero(model.nv)),
      tmp_f(VectorX::Zero(nf)),
      dtau_df(MatrixX::Zero(model.nv, nf)),
      d3a(Matrix3X::Zero(3, model.nv)),
      d3b(Matrix3X::Zero(3, model.nv)),
      d3c(Matrix3X::Zero(3, model.nv)),
      d3d(Matrix3X::Zero(3, model.nv)),
      d6a(Matrix6X::Zero(6, model.nv)),
      d6b(Matrix6X::Zero(6, model.nv)),
      d6c(Matrix6X::Zero(6, model.nv)),
      d6d(Matrix6X::Zero(6, model.nv)),
      Jl(Matrix6X::Zero(6, model.nv)) {}

StageData::StageData(const Model& model, int nu, int nf, int m, const CostSum& cost_sum, int ni)
    : a(VectorX::Zero(model.nv)),
      f(VectorX::Zero(nf)),
      u(VectorX::Zero(nu)),
      tau(VectorX::Zero(model.nv)),
      Psi(VectorX::Zero(nf)),
      psi(VectorX::Zero(nf)),
      C(VectorX::Zero(m)),
      ineq(VectorX::Zero(ni)),
      ineq_jacobian(MatrixX::Zero(ni, KnotLayout(model.nv, nu, nf).size())),
      ineq_slope(VectorX::Zero(ni)),
      g(model.nv, nu, nf),
      cost(cost_sum.createData(KnotLayout(model.nv, nu, nf))) {}

// ---- C/GMRES's relaxed barrier (docs/inequalities.md, "C/GMRES: relaxed barrier")

double relaxedBarrierValue(const StageInequalities& terms, const RelaxedBarrier& barrier,
                           const ContactSchedule* schedule, int i, const KnotPoint& x, StageData& d) {
  if (terms.rows() == 0) return 0.0;
  terms.value(schedule, i, x, d.ineq);
  double B = 0.0;
  for (Eigen::Index r = 0; r < d.ineq.size(); ++r) B += barrier.value(d.ineq[r]);
  return B;
}

// d/dz sum_r w B(g_r(z)) = G^T s with s_r = w B'(g_r), block by block of z = [dq, v, a, u, f].
// A row of a term on an inactive contact reads g = 1 with a zero Jacobian: it adds nothing.
void addRelaxedBarrierGradient(const StageInequalities& terms, const RelaxedBarrier& barrier,
                               const ContactSchedule* schedule, int i, const KnotPoint& x, StageData& d) {
  if (terms.rows() == 0) return;
  terms.value(schedule, i, x, d.ineq);
  terms.jacobian(schedule, i, x, d.ineq_jacobian);
  for (Eigen::Index r = 0; r < d.ineq.size(); ++r) d.ineq_slope[r] = barrier.derivative(d.ineq[r]);
  KnotGradient& g = d.g;
  const KnotLayout z(static_cast<int>(g.q.size()), static_cast<int>(g.u.size()), static_cast<int>(g.f.size()));
  const MatrixX& G = d.ineq_jacobian;
  g.q.noalias() += G.middleCols(z.q(), z.nv).transpose() * d.ineq_slope;
  g.v.noalias() += G.middleCols(z.v(), z.nv).transpose() * d.ineq_slope;
  g.a.noalias() += G.middleCols(z.a(), z.nv).transpose() * d.ineq_slope;
  if (z.nu > 0) g.u.noalias() += G.middleCols(z.u(), z.nu).transpose() * d.ineq_slope;
  if (z.nf > 0) g.f.noalias() += G.middleCols(z.f(), z.nf).transpose() * d.ineq_slope;
}

// ---- forward dynamics

ForwardDynamicsStage::ForwardDynamicsStage(const Model& model, CostSum cost,
                                           EqualityConstraints constraints, DerivativeMode mode,
                                           InequalityConstraints inequalities, RelaxedBarrier barrier)
    : model_(model),
      cost_(std::move(cost)),
      constraints_(std::move(constraints)),
      inequalities_(std::move(inequalities), model, model.nactuated(), {}, "ForwardDynamicsOcp"),
      barrier_(barrier),
      mode_(mode),
      nu_(model.nactuated()) {
  barrier_.check("ForwardDynamicsOcp");
  if (cost_.reads().f) fail("ForwardDynamicsOcp: the stage cost reads contact forces");
  for (const auto& c : constraints_) {
    if (!c) fail("ForwardDynamicsOcp: a user constraint is null");
    m_ += c->dim();
  }
  cost_.check(model, nu_, 0, false);
  // Kinematic terms read a world pass of their own: d.dynamics keeps the ABA pass that the
  // vector-Jacobian product reuses.
  kinematics_ = cost_.reads().kinematics;
}

StageData ForwardDynamicsStage::createData() const {
  return StageData(model_, nu_, 0, m_, cost_, inequalities_.rows());
}

StageWorkspace ForwardDynamicsStage::createWorkspace() const { return StageWorkspace(model_, 0, kinematics_); }

const VectorX& ForwardDynamicsStage::acceleration(const VectorX& q, const VectorX& v,
                                                  const Eigen::Ref<const VectorX>& Ui,
                                                  StageWorkspace& w, StageData& d) const {
  d.u = Ui.head(nu_);
  setTorque(d);
  d.a = aba(model_, w.dynamics, q, v, d.tau);
  return d.a;
}

void ForwardDynamicsStage::evaluate(const VectorX& q, const VectorX& v,
                                    const Eigen::Ref<const VectorX>& Ui, StageWorkspace& w,
                                    StageData& d) const {
  d.g.setZero();
  if (kinematics_) computeKinematicsWorld(model_, *w.world, q, v, d.a);
  const KnotPoint x = d.point(q, v, w);
  cost_.addGradient(x, d.cost, d.g);
  int k = 0;
  for (const auto& c : constraints_) {
    const int n = c->dim();
    c->value(x, d.C.segment(k, n));
    c->addVjp(x, Ui.segment(nu_ + k, n), d.g);
    k += n;
  }
  // u is the variable here: the barrier's u block is part of the u row directly (B23).
  addRelaxedBarrierGradient(inequalities_, barrier_, nullptr, 0, x, d);
}

double ForwardDynamicsStage::value(const VectorX& q, const VectorX& v,
                                   const Eigen::Ref<const VectorX>& Ui, StageWorkspace& w,
                                   StageData& d) const {
  if (kinematics_) computeKinematicsWorld(model_, *w.world, q, v, d.a);
  const KnotPoint x = d.point(q, v, w);
  double J = cost_.value(x, d.cost);
  int k = 0;
  for (const auto& c : constraints_) {
    const int n = c->dim();
    c->value(x, d.C.segment(k, n));
    J += Ui.segment(nu_ + k, n).dot(d.C.segment(k, n));
    k += n;
  }
  return J + relaxedBarrierValue(inequalities_, barrier_, nullptr, 0, x, d);
}

// FD_x^T w with w = gamma_{i+1} + g_a: a_i = FD(q_i, v_i, S^T u_i) enters the next velocity
// (through gamma_{i+1}) and any cost or constraint that reads it (through g_a).
void ForwardDynamicsStage::rows(const VectorX& q, const VectorX& v, StageWorkspace& w, StageData& d,
                                const VectorX& gamma_next, Eigen::Ref<VectorX> Fi, VectorX& wdq,
                                VectorX& wdv, VectorX& wdtau) const {
  Data& data = w.dynamics;
  w.beta = gamma_next + d.g.a;
  if (mode_ == DerivativeMode::VectorJacobian) {
    abaVjpAfterAba(model_, data, w.beta, wdq, wdv, wdtau);
  } else {
    computeAbaDerivatives(model_, data, q, v, d.tau);
    wdq.noalias() = data.ddq_dq.transpose() * w.beta;
    wdv.noalias() = data.ddq_dv.transpose() * w.beta;
    wdtau.noalias() = data.Minv.transpose() * w.beta;
  }
  for (int j = 0; j < nu_; ++j) Fi[j] = d.g.u[j] + wdtau[model_.actuated_dofs[j]];
  Fi.segment(nu_, m_) = d.C;
}

// ---- terminal knot

namespace {

// The terminal weight of the ramp on the gradient (the terminal knot reads only q and v).
void scaleGradient(double weight, KnotGradient& g) {
  if (weight == 1.0) return;
  g.q *= weight;
  g.v *= weight;
}

}  // namespace

TerminalStage::TerminalStage(const Model& model, CostSum cost, double ramp)
    : model_(model), cost_(std::move(cost)), ramp_(ramp) {
  cost_.check(model, 0, 0, true);
  kinematics_ = cost_.reads().kinematics;
}

StageData TerminalStage::createData() const { return StageData(model_, 0, 0, 0, cost_); }

StageWorkspace TerminalStage::createWorkspace() const { return StageWorkspace(model_, 0, kinematics_); }

void TerminalStage::prepare(double t, const VectorX& q, const VectorX& v, StageWorkspace& w,
                            StageData& d) const {
  d.t = t;
  d.a.setZero();
  if (kinematics_) computeKinematicsWorld(model_, *w.world, q, v, d.a);
}

double TerminalStage::value(double t, double horizon, const VectorX& q, const VectorX& v,
                            StageWorkspace& w, StageData& d) const {
  prepare(t, q, v, w, d);
  return terminalWeight(horizon, ramp_) * cost_.value(d.point(q, v, w), d.cost);
}

void TerminalStage::gradient(double t, double horizon, const VectorX& q, const VectorX& v,
                             StageWorkspace& w, StageData& d) const {
  prepare(t, q, v, w, d);
  d.g.setZero();
  cost_.addGradient(d.point(q, v, w), d.cost, d.g);
  scaleGradient(terminalWeight(horizon, ramp_), d.g);
}

double TerminalStage::linearize(double t, double horizon, const VectorX& q, const VectorX& v,
                                StageWorkspace& w, StageData& d, MatrixX& Hz,
                                Eigen::Ref<MatrixX> H) const {
  const double weight = terminalWeight(horizon, ramp_);
  prepare(t, q, v, w, d);
  d.g.setZero();
  Hz.setZero();
  const double value = weight * cost_.linearize(d.point(q, v, w), d.cost, d.g, Hz);
  scaleGradient(weight, d.g);
  H = weight * Hz.topLeftCorner(2 * model_.nv, 2 * model_.nv);
  return value;
}

}  // namespace idmpc
