// The multiple-shooting problem of docs/newton.md: its linearisation into an LqProblem, its
// objective and equalities at a trial point, and the retraction of a step.

#include "idmpc/ocp/multiple_shooting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "idmpc/error.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/util/memory.hpp"

namespace idmpc {

MultipleShootingProblem::MultipleShootingProblem(const InverseDynamicsOcp& ocp)
    : ShootingProblem(ocp.model(), ocp.terminal(), ocp.N(), ocp.model().nv, ocp.contactSchedule().dim(), 0,
                      ocp.stage().linearizationEqualities(), ocp.stage().inequalities().rows(), ocp.threads()),
      ocp_(ocp),
      stage_(ocp.stage()),
      eval_data_(ocp.stage().createData()),
      eval_ws_(ocp.stage().createWorkspace()) {
  // Refused before the stages are allocated: one stage's measured bytes times N
  // (docs/layers.md, "Threads").
  checkStageMemory("MultipleShootingProblem",
                   "the stage data, workspaces and linearisations",
                   N_,
                   bytesOf([&] {
                     return std::make_tuple(stage_.createData(),
                                            stage_.createLinearizationWorkspace(),
                                            stage_.createLinearization());
                   }));
  data_.reserve(static_cast<size_t>(N_));
  ws_.reserve(static_cast<size_t>(N_));
  lin_.reserve(static_cast<size_t>(N_));
  for (int i = 0; i < N_; ++i) {
    data_.push_back(stage_.createData());
    ws_.push_back(stage_.createLinearizationWorkspace());
    lin_.push_back(stage_.createLinearization());
  }
  stage_cost_.assign(static_cast<size_t>(N_), 0.0);
  warm_.assign(static_cast<size_t>(ocp.contactSchedule().numContacts()), 0);
  was_active_.assign(static_cast<size_t>(N_ * ocp.contactSchedule().numContacts()), 0);
  affine_ = stage_.inequalities().affineRows(KnotLayout(nv_, nv_, nf_).u(), nv_);
  Jr_ = MatrixX::Zero(nv_, nv_);
  c_ = VectorX::Zero(m_);
  q_app_ = VectorX::Zero(model_.nq);
  v_app_ = VectorX::Zero(nv_);
  tau_ = v_app_;
  Ui_ = VectorX::Zero(stage_.layout().size);
  Uk_ = Ui_;
  gp_ = VectorX::Zero(3 * nv_ + nf_);
  gm_ = gp_;
  qk_ = phi_;
  vk_ = step_;
  Hd_ = MatrixX::Zero(3 * nv_ + nf_, 3 * nv_ + nf_);
}

void MultipleShootingProblem::toU(const ShootingIterate& z, const LqSolution& multipliers,
                                  double horizon, VectorX& U) const {
  checkIterate(z);
  if (multipliers.mu.size() != static_cast<size_t>(N_)) {
    fail("MultipleShootingProblem::toU: the multipliers have ", multipliers.mu.size(), " stages, not ", N_);
  }
  const StageLayout& L = stage_.layout();
  const int np = L.nnu;
  const double dtau = horizon / N_;
  U.resize(ocp_.dimU());
  for (int i = 0; i < N_; ++i) {
    const VectorX& mu = multipliers.mu[static_cast<size_t>(i)];
    auto Ui = U.segment(i * L.size, L.size);
    Ui.segment(L.a, nv_) = z.a[static_cast<size_t>(i)];
    Ui.segment(L.f, nf_) = z.f[static_cast<size_t>(i)];
    Ui.segment(L.nu, np) = mu.head(np) / dtau;
    Ui.segment(L.eta, nf_) = mu.segment(np, nf_) / dtau;
    Ui.segment(L.mu, L.nmu) = mu.tail(L.nmu) / dtau;
  }
}

void MultipleShootingProblem::iterateFromU(const VectorX& x, double horizon, const VectorX& U,
                                           ShootingIterate& z) const {
  checkVector(x, model_.nq + nv_, "MultipleShootingProblem::iterateFromU: x");
  const ConstIdBlocks B = ocp_.blocks(U);
  const double dtau = horizon / N_;
  z = createIterate();
  z.q[0] = x.head(model_.nq);
  z.v[0] = x.tail(nv_);
  for (int i = 0; i < N_; ++i) {
    z.a[i] = B.a(i);
    z.f[i] = B.f(i);
    z.q[i + 1] = integrate(model_, z.q[i], VectorX(dtau * z.v[i]));
    z.v[i + 1] = z.v[i] + dtau * z.a[i];
  }
}

void MultipleShootingProblem::loadStage(int i, double ti, const ShootingIterate& z) {
  StageData& d = data_[static_cast<size_t>(i)];
  d.t = ti;
  d.a = z.a[static_cast<size_t>(i)];
  d.f = z.f[static_cast<size_t>(i)];
}

// The state equation of stage i (docs/newton.md, "State equation"): the configuration rows of
// ShootingProblem, and v_{i+1} = v_i + dtau a_i, linear. All of its curvature is then within
// stage i (see stateEquationHessian).
void MultipleShootingProblem::linearizeStateEquation(int i, double dtau, const ShootingIterate& z,
                                                     LqStage& s, StateScratch& w) const {
  const size_t k = static_cast<size_t>(i);
  const int nv = nv_;
  linearizeConfigurationRows(i, dtau, z, s, w);
  s.A.bottomLeftCorner(nv, nv).setZero();
  s.A.bottomRightCorner(nv, nv).setIdentity();
  s.B.bottomRows(nv).setZero();
  s.B.block(nv, 0, nv, nv).diagonal().setConstant(dtau);
  s.euler_dtau = dtau;  // the Riccati recursion exploits this structure
  s.b.tail(nv) = z.v[k] + dtau * z.a[k] - z.v[k + 1];
}

// The Hessian of lambda_q^T F(dq_i, dv_i) (lambda_q: the configuration rows of the state
// equation's multiplier) added to stage i's Qxx, by central differences of its gradient
// [Fq^T lambda_q; Fv^T lambda_q] along q_i (+) xi (Jq composed with the retraction's Jexp) and
// v_i + xi. Zero for vector-space joints, whose F is linear.
void MultipleShootingProblem::stateEquationHessian(int i, double dtau, const ShootingIterate& z,
                                                   const VectorX& lambda_q, LqStage& s) {
  if (model_.nq == model_.nv) return;  // vector-space joints only: F is linear
  const size_t k0 = static_cast<size_t>(i);
  const int nv = nv_;
  const double eps = 1e-5;
  for (int k = 0; k < 2 * nv; ++k) {
    for (int sign = 1; sign >= -1; sign -= 2) {
      dq_.setZero();
      vk_ = z.v[k0];
      if (k < nv) dq_[k] = sign * eps; else vk_[k - nv] += sign * eps;
      integrate(model_, z.q[k0], dq_, qk_);
      StateScratch& w = scratch_[0];
      stateEquationJacobians(qk_, vk_, z.q[k0 + 1], dtau, w);
      dIntegrateDv(model_, z.q[k0], dq_, Jr_);
      VectorX& g = sign > 0 ? gp_ : gm_;
      g.head(nv).noalias() = Jr_.transpose() * (w.Fq.transpose() * lambda_q);
      g.segment(nv, nv).noalias() = w.Fv.transpose() * lambda_q;
    }
    Hd_.col(k).head(2 * nv) = (gp_.head(2 * nv) - gm_.head(2 * nv)) / (2 * eps);
  }
  const auto H = Hd_.topLeftCorner(2 * nv, 2 * nv);
  s.Qxx += 0.5 * (H + H.transpose());
}

double MultipleShootingProblem::stateEquationViolation(int i, double dtau, const ShootingIterate& z) {
  const size_t k = static_cast<size_t>(i);
  return configurationViolation(i, dtau, z) + (z.v[k] + dtau * z.a[k] - z.v[k + 1]).lpNorm<1>();
}

double MultipleShootingProblem::linearize(double t, const VectorX& x, double horizon,
                                          const ShootingIterate& z, LqProblem& lq) {
  checkLinearizeInputs(x, horizon, lq, "MultipleShootingProblem::linearize");
  checkIterate(z);
  const double dtau = horizon / N_;
  const ContactSchedule& schedule = ocp_.contactSchedule();
  // The stages are independent given z (docs/newton.md, "Threads"): each has its data,
  // workspace and LQ blocks; the state equation's scratch is per thread.
  auto stage = [&](int i, int thread) {
    const size_t k = static_cast<size_t>(i);
    loadStage(i, t + i * dtau, z);
    stage_cost_[k] =
        dtau * stage_.linearize(schedule, i, z.q[k], z.v[k], ws_[k], data_[k], lin_[k], interiorPoint(i, z), dtau);
    LqStage& s = lq.stages[k];
    loadCostAndEqualities(lin_[k], dtau, s);
    linearizeStateEquation(i, dtau, z, s, scratch_[static_cast<size_t>(thread)]);
  };
  forEachStage(stage);
  double J = linearizeTerminalAndInitial(t, x, horizon, z, lq);
  for (double L : stage_cost_) J += L;
  return J;
}

double MultipleShootingProblem::linearize(double t, const VectorX& x, double horizon,
                                          const ShootingIterate& z, LqProblem& lq, HessianMode mode,
                                          const LqSolution& multipliers) {
  if (mode != HessianMode::GaussNewton && ni_ > 0) {
    fail("MultipleShootingProblem: LagrangianDifferences Hessians are not available with inequality "
         "terms (docs/inequalities.md); use GaussNewton");
  }
  if (mode != HessianMode::GaussNewton && ocp_.contactSchedule().touchdownConstraints()) {
    fail("MultipleShootingProblem: LagrangianDifferences Hessians are not available with touch-down "
         "constraints (docs/walking.md); use GaussNewton");
  }
  const double J = linearize(t, x, horizon, z, lq);
  if (mode == HessianMode::GaussNewton) return J;
  if (multipliers.mu.size() != static_cast<size_t>(N_)) {
    fail("MultipleShootingProblem::linearize: the multipliers have ", multipliers.mu.size(),
         " stages, the problem ", N_);
  }
  const double dtau = horizon / N_;
  for (int i = 0; i < N_; ++i) {
    const size_t k = static_cast<size_t>(i);
    const VectorX& mu = multipliers.mu[k];
    checkVector(mu, m_, "MultipleShootingProblem::linearize: mu_i");
    checkVector(multipliers.lambda[k + 1], 2 * nv_, "MultipleShootingProblem::linearize: lambda_i");
    lagrangianHessian(i, t + i * dtau, dtau, z, mu, lq.stages[k]);
    stateEquationHessian(i, dtau, z, multipliers.lambda[k + 1].head(nv_), lq.stages[k]);
  }
  terminalHessian(t + horizon, horizon, z, lq.QN);
  return J;
}

// The gradient in y = [dq, dv, da, df] of the stage Lagrangian with U_i = Uk_ (the C/GMRES
// stage evaluation: L_y + ID_y^T beta + Psi_y^T eta + C_y^T mu, u condensed).
void MultipleShootingProblem::stageGradient(int i, const VectorX& q, const VectorX& v, VectorX& g) {
  const ContactSchedule& schedule = ocp_.contactSchedule();
  stage_.loadVariables(schedule, i, Uk_, eval_data_);
  stage_.evaluate(schedule, i, q, v, Uk_, eval_ws_, eval_data_);
  const KnotGradient& kg = eval_data_.g;
  g << kg.q, kg.v, kg.a, kg.f;
}

// Stage i's Hessian of dtau L_i + mu^T c_i (docs/newton.md, "Hessians"): the LQ multipliers
// mu = [passive; contacts; user] are dtau times C/GMRES's [nu; eta; mu] of the same
// Lagrangian, and column k is the central difference of its gradient along e_k (on the
// manifold for dq).
void MultipleShootingProblem::lagrangianHessian(int i, double ti, double dtau, const ShootingIterate& z,
                                                const VectorX& mu, LqStage& s) {
  const StageLayout& L = stage_.layout();
  const size_t k0 = static_cast<size_t>(i);
  const int nv = nv_, ny = 3 * nv_ + nf_, np = L.nnu, nm = L.nmu;
  Ui_.setZero();
  Ui_.segment(L.a, nv) = z.a[k0];
  Ui_.segment(L.f, nf_) = z.f[k0];
  Ui_.segment(L.nu, np) = mu.head(np) / dtau;
  Ui_.segment(L.eta, nf_) = mu.segment(np, nf_) / dtau;
  Ui_.segment(L.mu, nm) = mu.tail(nm) / dtau;
  eval_data_.t = ti;
  const double eps = 1e-5;
  for (int k = 0; k < ny; ++k) {
    for (int sign = 1; sign >= -1; sign -= 2) {
      Uk_ = Ui_;
      const VectorX* q = &z.q[k0];
      step_ = z.v[k0];
      if (k < nv) {
        dq_.setZero();
        dq_[k] = sign * eps;
        integrate(model_, z.q[k0], dq_, qk_);
        q = &qk_;
      } else if (k < 2 * nv) {
        step_[k - nv] += sign * eps;
      } else if (k < 3 * nv) {
        Uk_[L.a + k - 2 * nv] += sign * eps;
      } else {
        Uk_[L.f + k - 3 * nv] += sign * eps;
      }
      VectorX& g = sign > 0 ? gp_ : gm_;
      stageGradient(i, *q, step_, g);
      if (k < nv) retractionGradient(z.q[k0], g);
    }
    Hd_.col(k) = (dtau / (2 * eps)) * (gp_ - gm_);
  }
  const int nx = 2 * nv, nw = nv + nf_;
  s.Qxx = 0.5 * (Hd_.topLeftCorner(nx, nx) + Hd_.topLeftCorner(nx, nx).transpose());
  s.Qxw = 0.5 * (Hd_.topRightCorner(nx, nw) + Hd_.bottomLeftCorner(nw, nx).transpose());
  s.Qww = 0.5 * (Hd_.bottomRightCorner(nw, nw) + Hd_.bottomRightCorner(nw, nw).transpose());
}

// The gradient of f(q (+) xi) in xi at xi = dq_ from the tangent gradient of f at q (+) dq_
// (the first nv entries of g): Jexp^T g, d (q (+) xi) / d xi being Jexp in the tangent
// coordinates of q (+) xi. Differences of it give the Hessian of f along the retraction
// q (+) xi that the Newton step uses (docs/newton.md, "Hessians"); differences of the tangent
// gradient alone would add a first-order term in the gradient on a Lie group.
void MultipleShootingProblem::retractionGradient(const VectorX& q, VectorX& g) {
  StateScratch& w = scratch_[0];
  dIntegrateDv(model_, q, dq_, w.Jv);
  w.cq = g.head(nv_);
  g.head(nv_).noalias() = w.Jv.transpose() * w.cq;
}

// The terminal cost's Hessian by central differences of its analytical gradient.
void MultipleShootingProblem::terminalHessian(double tN, double horizon, const ShootingIterate& z,
                                              MatrixX& QN) {
  const size_t n = static_cast<size_t>(N_);
  const int nv = nv_;
  const double eps = 1e-5;
  for (int k = 0; k < 2 * nv; ++k) {
    for (int sign = 1; sign >= -1; sign -= 2) {
      qk_ = z.q[n];
      step_ = z.v[n];
      if (k < nv) {
        dq_.setZero();
        dq_[k] = sign * eps;
        integrate(model_, z.q[n], dq_, qk_);
      } else {
        step_[k - nv] += sign * eps;
      }
      ocp_.terminal().gradient(tN, horizon, qk_, step_, terminal_ws_, terminal_data_);
      VectorX& g = sign > 0 ? gp_ : gm_;
      g.head(nv) = terminal_data_.g.q;
      g.segment(nv, nv) = terminal_data_.g.v;
      if (k < nv) retractionGradient(z.q[n], g);
    }
    Hd_.col(k).head(2 * nv) = (gp_.head(2 * nv) - gm_.head(2 * nv)) / (2 * eps);
  }
  QN = 0.5 * (Hd_.topLeftCorner(2 * nv, 2 * nv) + Hd_.topLeftCorner(2 * nv, 2 * nv).transpose());
  ocp_.terminal().gradient(tN, horizon, z.q[n], z.v[n], terminal_ws_, terminal_data_);
}

MultipleShootingProblem::Evaluation MultipleShootingProblem::evaluate(double t, const VectorX& x,
                                                                      double horizon,
                                                                      const ShootingIterate& z) {
  checkVector(x, model_.nq + nv_, "MultipleShootingProblem::evaluate: x");
  checkIterate(z);
  const double dtau = horizon / N_;
  const ContactSchedule& schedule = ocp_.contactSchedule();
  Evaluation e;
  for (int i = 0; i < N_; ++i) {
    const size_t k = static_cast<size_t>(i);
    loadStage(i, t + i * dtau, z);
    e.cost += dtau * stage_.valueAndEqualities(schedule, i, z.q[k], z.v[k], ws_[k], data_[k], c_, dtau);
    e.violation += c_.lpNorm<1>() + stateEquationViolation(i, dtau, z);
    addInequalities(i, dtau, data_[k].ineq, z, e);
  }
  evaluateTerminalAndInitial(t, x, horizon, z, e);
  return e;
}

const VectorX& MultipleShootingProblem::appliedTorque(const VectorX& x, double delay,
                                                      const ShootingIterate& z) {
  checkVector(x, model_.nq + nv_, "MultipleShootingProblem::appliedTorque: x");
  if (!(delay >= 0.0) || !std::isfinite(delay)) {
    fail("MultipleShootingProblem::appliedTorque: the delay must be finite and >= 0, got ", delay);
  }
  if (delay > 0.0) {
    step_ = delay * x.tail(nv_);
    integrate(model_, x.head(model_.nq), step_, q_app_);
    v_app_ = x.tail(nv_) + delay * z.a[0];
  } else {
    q_app_ = x.head(model_.nq);
    v_app_ = x.tail(nv_);
  }
  tau_ = torque(q_app_, v_app_, z);
  for (int k : model_.passive_dofs) tau_[k] = 0.0;
  return tau_;
}

const VectorX& MultipleShootingProblem::torque(const VectorX& q, const VectorX& v,
                                               const ShootingIterate& z) {
  checkVector(q, model_.nq, "MultipleShootingProblem::torque: q");
  checkVector(v, nv_, "MultipleShootingProblem::torque: v");
  if (z.a.size() != static_cast<size_t>(N_) || z.f.size() != static_cast<size_t>(N_) ||
      z.a[0].size() != nv_ || z.f[0].size() != nf_) {
    fail("MultipleShootingProblem::torque: the iterate does not fit the problem");
  }
  StageData& d = data_[0];
  d.a = z.a[0];
  d.f = z.f[0];
  stage_.torque(q, v, ws_[0], d, d.tau);
  return d.tau;
}

// d.ineq's rows of the contact terms of stage i at d.f (the other rows as they were).
void MultipleShootingProblem::contactRowValues(int i, const ShootingIterate& z, StageData& d) {
  const ContactSchedule& schedule = ocp_.contactSchedule();
  const StageInequalities& terms = stage_.inequalities();
  const size_t k = static_cast<size_t>(i);
  const KnotPoint x = d.point(z.q[k], z.v[k], ws_[k]);
  int r = 0;
  for (size_t term = 0; term < terms.terms().size(); ++term) {
    const int n = terms.terms()[term]->dim(), c = terms.termContact(term);
    if (c >= 0 && schedule.active(i, c)) terms.terms()[term]->value(x, d.ineq.segment(r, n));
    r += n;
  }
}

void MultipleShootingProblem::warmStartSchedule(ShootingIterate& z) {
  const ContactSchedule& schedule = ocp_.contactSchedule();
  const StageInequalities& terms = stage_.inequalities();
  const int nc = schedule.numContacts();
  const double weight = model_.totalMass() * -model_.gravity.z();
  const double floor = std::sqrt(barrier());
  for (int i = 0; i < N_; ++i) {
    const size_t k = static_cast<size_t>(i);
    StageData& d = data_[k];
    // The contact terms' values at the shifted forces (they read f alone).
    if (ni_ > 0) {
      d.f = z.f[k];
      contactRowValues(i, z, d);
    }
    bool changed = false;
    for (int c = 0; c < nc; ++c) {
      const size_t slot = static_cast<size_t>(i * nc + c);
      const bool active = schedule.active(i, c), landed = have_schedule_ && !was_active_[slot];
      was_active_[slot] = active ? 1 : 0;
      warm_[static_cast<size_t>(c)] = 0;
      if (!active || schedule.contact(c).type != ContactType::Point) continue;
      auto fc = z.f[k].segment<3>(schedule.offset(c));
      // Its rows' smallest value at the shifted force.
      double margin = std::numeric_limits<double>::infinity();
      int r = 0;
      for (size_t term = 0; term < terms.terms().size(); ++term) {
        const int n = terms.terms()[term]->dim();
        if (terms.termContact(term) == c) margin = std::min(margin, d.ineq.segment(r, n).minCoeff());
        r += n;
      }
      const bool reset = fc.lpNorm<Eigen::Infinity>() <= 1e-9 * weight || margin < -1e-12 * weight ||
                         (landed && margin < floor);
      if (!reset) continue;
      fc.setZero();
      fc.z() = weight / schedule.numActive(i);
      warm_[static_cast<size_t>(c)] = 1;
      changed = true;
    }
    if (!changed || ni_ == 0) continue;
    d.f = z.f[k];
    contactRowValues(i, z, d);
    int r = 0;
    for (size_t term = 0; term < terms.terms().size(); ++term) {
      const int n = terms.terms()[term]->dim(), c = terms.termContact(term);
      if (c >= 0 && warm_[static_cast<size_t>(c)]) {
        for (int j = r; j < r + n; ++j) {
          z.slack[k][j] = std::max(d.ineq[j], floor);
          z.dual[k][j] = barrier() / z.slack[k][j];
        }
      }
      r += n;
    }
  }
  have_schedule_ = true;
}

}  // namespace idmpc
