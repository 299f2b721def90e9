#include "idmpc/ocp/forward_dynamics_ocp.hpp"

#include <cmath>

#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/ocp/horizon.hpp"

namespace idmpc {

ForwardDynamicsOcp::ForwardDynamicsOcp(const Model& model,
                                       CostSum stage_cost,
                                       CostSum terminal_cost,
                                       ForwardDynamicsOcpSettings settings,
                                       EqualityConstraints constraints)
    : model_(model),
      stage_cost_(std::move(stage_cost)),
      terminal_cost_(std::move(terminal_cost)),
      settings_(std::move(settings)),
      constraints_(std::move(constraints)),
      N_(settings_.N),
      nu_(model.nactuated()),
      data_(model) {
  if (N_ < 1) fail("ForwardDynamicsOcp: the number of stages N must be at least 1, got ", N_);
  if (!(settings_.terminal_ramp >= 0.0) || !std::isfinite(settings_.terminal_ramp)) {
    fail("ForwardDynamicsOcp: terminal_ramp must be finite and >= 0 (0: off), got ", settings_.terminal_ramp);
  }
  if (settings_.acceleration_weight.size() != 0 &&
      settings_.acceleration_weight.size() != model.nv) {
    fail("ForwardDynamicsOcp: acceleration weight has size ", settings_.acceleration_weight.size(),
         ", the model has nv = ", model.nv);
  }
  if (stage_cost_.usesForces()) fail("ForwardDynamicsOcp: the stage cost reads contact forces");
  for (const auto& c : constraints_) {
    if (!c) fail("ForwardDynamicsOcp: a user constraint is null");
    m_ += c->dim();
  }
  stage_size_ = nu_ + m_;
  stage_cost_.check(model, nu_, 0, false);
  terminal_cost_.check(model, nu_, 0, true);
  const int nv = model.nv;
  traj_ = StateTrajectory(model, N_);
  costates_ = CostateRecursion(nv);
  stage_data_.assign(N_, Data(model));
  tau_.assign(N_, VectorX::Zero(nv));
  u_.assign(N_, VectorX::Zero(nu_));
  C_.assign(N_, VectorX::Zero(m_));
  g_ = KnotGradient(nv, nu_, 0);
  terminal_g_ = KnotGradient(nv, nu_, 0);
  gamma_next_ = tmp_nv_ = wdq_ = wdv_ = wdtau_ = Qa_a_ = Qa_a_prev_ = hq_ = hv_ = torque_ =
      VectorX::Zero(nv);
}

int ForwardDynamicsOcp::stageOffset(const VectorX& U, int i) const {
  if (U.size() != dimU()) fail("ForwardDynamicsOcp: the vector has ", U.size(), " entries, dimU = ", dimU());
  if (i < 0 || i >= N_) fail("ForwardDynamicsOcp: stage ", i, " out of range (N = ", N_, ")");
  return i * stage_size_;
}

void ForwardDynamicsOcp::checkSizes(const VectorX& x, const VectorX& U, const char* function) const {
  if (x.size() != dimX() || U.size() != dimU()) {
    fail("ForwardDynamicsOcp::", function, ": x has ", x.size(), " entries (nq + nv = ", dimX(), "), U has ",
         U.size(), " (dimU = ", dimU(), ")");
  }
}

void ForwardDynamicsOcp::checkInputs(const VectorX& x, const VectorX& U) const {
  checkVector(x, dimX(), "ForwardDynamicsOcp: state x = [q; v]");
  checkVector(U, dimU(), "ForwardDynamicsOcp: decision vector U");
}

// The rollout (31)-(32) with a_i = FD(q_i, v_i, S^T u_i) by ABA, each stage on its own Data
// so that the residual's vector-Jacobian products reuse its factorisation.
void ForwardDynamicsOcp::rollout(const VectorX& x, double dtau, const VectorX& U) {
  auto acceleration = [&](int i, const VectorX& q, const VectorX& v) -> const VectorX& {
    u_[i] = U.segment(i * stage_size_, nu_);
    tau_[i].setZero();
    for (int k = 0; k < nu_; ++k) tau_[i][model_.actuated_dofs[k]] = u_[i][k];
    return aba(model_, stage_data_[i], q, v, tau_[i]);
  };
  idmpc::rollout(model_, x, dtau, acceleration, traj_, tmp_nv_);
  for (int i = 0; i < N_; ++i) computeIntervalMaps(model_, i, traj_);
}

const VectorX& ForwardDynamicsOcp::a(int i) const { return stage_data_[i].ddq; }

void ForwardDynamicsOcp::residual(double t, const VectorX& x, double horizon, const VectorX& U,
                                  VectorX& F) {
  checkSizes(x, U, "residual");
  const double dtau = horizon / N_;
  const Weight& Qa = settings_.acceleration_weight;
  const bool penalty = Qa.size() != 0;
  rollout(x, dtau, U);
  F.resize(dimU());

  // Terminal conditions; the acceleration penalty (40) of the last interval adds
  // dtau dLa/dv_N = Q_a a_{N-1} to gamma_N.
  terminal_g_.setZero();
  const KnotPoint xN{t + horizon, traj_.q[N_], traj_.v[N_], empty_, empty_, empty_};
  terminal_cost_.addGradient(xN, terminal_g_);
  const double w_phi = terminalWeight(horizon, settings_.terminal_ramp);
  if (w_phi != 1.0) {
    terminal_g_.q *= w_phi;
    terminal_g_.v *= w_phi;
  }
  costates_.terminal(model_, traj_, terminal_g_.q, terminal_g_.v);
  if (penalty) {
    Qa.apply(a(N_ - 1), Qa_a_);
    costates_.gamma() += Qa_a_;
  }
  for (int i = N_ - 1; i >= 0; --i) {
    const int off = i * stage_size_;
    Data& data = stage_data_[i];
    g_.setZero();
    const KnotPoint xi{t + i * dtau, traj_.q[i], traj_.v[i], data.ddq, u_[i], empty_};
    stage_cost_.addGradient(xi, g_);
    int k = 0;
    for (const auto& c : constraints_) {
      const int d = c->dim();
      c->value(xi, C_[i].segment(k, d));
      c->addVjp(xi, U.segment(off + nu_ + k, d), g_);
      k += d;
    }
    // FD_x^T (gamma_{i+1} + g_a): a_i = FD(q_i, v_i, S^T u_i) enters the next velocity
    // (through gamma_{i+1}) and any cost or constraint that reads it (through g_a).
    gamma_next_ = costates_.gamma() + g_.a;
    if (settings_.derivatives == DerivativeMode::VectorJacobian) {
      abaVjpAfterAba(model_, data, gamma_next_, wdq_, wdv_, wdtau_);
    } else {
      computeAbaDerivatives(model_, data, traj_.q[i], traj_.v[i], tau_[i]);
      wdq_.noalias() = data.ddq_dq.transpose() * gamma_next_;
      wdv_.noalias() = data.ddq_dv.transpose() * gamma_next_;
      wdtau_.noalias() = data.Minv.transpose() * gamma_next_;
    }
    // The u row of stage i (Appendix B, with gamma_{i+1}), then the constraint rows.
    for (int j = 0; j < nu_; ++j) F[off + j] = g_.u[j] + wdtau_[model_.actuated_dofs[j]];
    F.segment(off + nu_, m_) = C_[i];
    if (i == 0) break;
    // The costates with h_x = L_x + FD_x^T gamma_{i+1}, and the penalty (40) of the two
    // intervals around v_i: dtau (dLa/dv-(v_i, v_{i+1}) + dLa/dv+(v_{i-1}, v_i))
    // = Q_a a_{i-1} - Q_a a_i.
    hq_ = g_.q + wdq_;
    hv_ = g_.v + wdv_;
    costates_.step(model_, traj_, i, dtau, hq_, hv_);
    if (penalty) {
      Qa.apply(data.ddq, Qa_a_);
      Qa.apply(a(i - 1), Qa_a_prev_);
      costates_.gamma() += Qa_a_prev_ - Qa_a_;
    }
  }
}

double ForwardDynamicsOcp::augmentedCost(double t, const VectorX& x, double horizon,
                                         const VectorX& U) {
  checkSizes(x, U, "augmentedCost");
  const double dtau = horizon / N_;
  rollout(x, dtau, U);
  double J = 0.0;
  for (int i = 0; i < N_; ++i) {
    const KnotPoint xi{t + i * dtau, traj_.q[i], traj_.v[i], a(i), u_[i], empty_};
    double Ji = stage_cost_.value(xi);
    if (settings_.acceleration_weight.size() != 0) {
      Ji += settings_.acceleration_weight.halfQuadratic(a(i));
    }
    int k = 0;
    for (const auto& c : constraints_) {
      const int d = c->dim();
      c->value(xi, C_[i].segment(k, d));
      Ji += U.segment(i * stage_size_ + nu_ + k, d).dot(C_[i].segment(k, d));
      k += d;
    }
    J += Ji * dtau;
  }
  const KnotPoint xN{t + horizon, traj_.q[N_], traj_.v[N_], empty_, empty_, empty_};
  return J + terminalWeight(horizon, settings_.terminal_ramp) * terminal_cost_.value(xN);
}

void ForwardDynamicsOcp::predictState(const VectorX& x, const VectorX& U, double h,
                                      VectorX& x_next) {
  checkSizes(x, U, "predictState");
  const int nq = model_.nq, nv = model_.nv;
  x_next.resize(nq + nv);
  const VectorX& tau = torque(U);
  tmp_nv_ = x.tail(nv);
  const VectorX& a = aba(model_, data_, x.head(nq), tmp_nv_, tau);
  x_next.tail(nv) = x.tail(nv) + h * a;
  tmp_nv_ = h * x.tail(nv);
  integrate(model_, x.head(nq), tmp_nv_, x_next.head(nq));
}

const VectorX& ForwardDynamicsOcp::torque(const VectorX& U) {
  if (U.size() != dimU()) fail("ForwardDynamicsOcp::torque: U has ", U.size(), " entries, dimU = ", dimU());
  torque_.setZero();
  for (int k = 0; k < nu_; ++k) torque_[model_.actuated_dofs[k]] = U[k];
  return torque_;
}

}  // namespace idmpc
