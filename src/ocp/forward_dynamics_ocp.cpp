#include "idmpc/ocp/forward_dynamics_ocp.hpp"

#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/configuration.hpp"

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
  q_.assign(N_ + 1, VectorX::Zero(model.nq));
  v_.assign(N_ + 1, VectorX::Zero(nv));
  a_.assign(N_, VectorX::Zero(nv));
  tau_.assign(N_, VectorX::Zero(nv));
  u_.assign(N_, VectorX::Zero(nu_));
  C_.assign(N_, VectorX::Zero(m_));
  g_ = KnotGradient(nv, nu_, 0);
  terminal_g_ = KnotGradient(nv, nu_, 0);
  lambda_ = gamma_ = gamma_next_ = tmp_nv_ = wdq_ = wdv_ = wdtau_ = Qa_a_ = Qa_a_prev_ =
      torque_ = VectorX::Zero(nv);
}

void ForwardDynamicsOcp::checkInputs(const VectorX& x, const VectorX& U) const {
  checkVector(x, dimX(), "ForwardDynamicsOcp: state x = [q; v]");
  checkVector(U, dimU(), "ForwardDynamicsOcp: decision vector U");
}

void ForwardDynamicsOcp::rollout(const VectorX& x, double dtau, const VectorX& U) {
  q_[0] = x.head(model_.nq);
  v_[0] = x.tail(model_.nv);
  for (int i = 0; i < N_; ++i) {
    u_[i] = U.segment(i * stage_size_, nu_);
    tau_[i].setZero();
    for (int k = 0; k < nu_; ++k) tau_[i][model_.actuated_dofs[k]] = u_[i][k];
    a_[i] = aba(model_, data_, q_[i], v_[i], tau_[i]);
    v_[i + 1] = v_[i] + dtau * a_[i];
    tmp_nv_ = dtau * v_[i];
    integrate(model_, q_[i], tmp_nv_, q_[i + 1]);
  }
}

void ForwardDynamicsOcp::residual(double t, const VectorX& x, double horizon, const VectorX& U,
                                  VectorX& F) {
  const double dtau = horizon / N_;
  const Weight& Qa = settings_.acceleration_weight;
  const bool penalty = Qa.size() != 0;
  rollout(x, dtau, U);
  F.resize(dimU());

  terminal_g_.setZero();
  const KnotPoint xN{t + horizon, q_[N_], v_[N_], empty_, empty_, empty_};
  terminal_cost_.addGradient(xN, terminal_g_);
  dDifferenceDq1InverseTransposeTimes(model_, q_[N_ - 1], q_[N_], terminal_g_.q, lambda_);
  // gamma_N = phi_v + dtau dLa/dv+ (v_{N-1}, v_N) = phi_v + Q_a a_{N-1}.
  gamma_ = terminal_g_.v;
  if (penalty) {
    Qa.apply(a_[N_ - 1], Qa_a_);
    gamma_ += Qa_a_;
  }
  for (int i = N_ - 1; i >= 0; --i) {
    const int off = i * stage_size_;
    g_.setZero();
    const KnotPoint xi{t + i * dtau, q_[i], v_[i], a_[i], u_[i], empty_};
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
    gamma_next_ = gamma_ + g_.a;
    if (settings_.derivatives == DerivativeMode::VectorJacobian) {
      abaVjp(model_, data_, q_[i], v_[i], tau_[i], gamma_next_, wdq_, wdv_, wdtau_);
    } else {
      computeAbaDerivatives(model_, data_, q_[i], v_[i], tau_[i]);
      wdq_.noalias() = data_.ddq_dq.transpose() * gamma_next_;
      wdv_.noalias() = data_.ddq_dv.transpose() * gamma_next_;
      wdtau_.noalias() = data_.Minv.transpose() * gamma_next_;
    }
    for (int j = 0; j < nu_; ++j) F[off + j] = g_.u[j] + wdtau_[model_.actuated_dofs[j]];
    F.segment(off + nu_, m_) = C_[i];
    if (i == 0) break;
    // gamma_i = gamma_{i+1} + dtau (lambda_{i+1} + L_v + FD_v^T gamma_{i+1})
    //           + dtau (dLa/dv-(v_i, v_{i+1}) + dLa/dv+(v_{i-1}, v_i))
    //         = ... - Q_a a_i + Q_a a_{i-1};
    // lambda_i = Dp^-T [ -Dm^T lambda_{i+1} + dtau (L_q + FD_q^T gamma_{i+1}) ].
    gamma_ += dtau * (lambda_ + g_.v + wdv_);
    if (penalty) {
      Qa.apply(a_[i], Qa_a_);
      Qa.apply(a_[i - 1], Qa_a_prev_);
      gamma_ += Qa_a_prev_ - Qa_a_;
    }
    dDifferenceDq0TransposeTimes(model_, q_[i], q_[i + 1], lambda_, tmp_nv_);
    tmp_nv_ = dtau * (g_.q + wdq_) - tmp_nv_;
    dDifferenceDq1InverseTransposeTimes(model_, q_[i - 1], q_[i], tmp_nv_, lambda_);
  }
}

double ForwardDynamicsOcp::augmentedCost(double t, const VectorX& x, double horizon,
                                         const VectorX& U) {
  const double dtau = horizon / N_;
  rollout(x, dtau, U);
  double J = 0.0;
  for (int i = 0; i < N_; ++i) {
    const KnotPoint xi{t + i * dtau, q_[i], v_[i], a_[i], u_[i], empty_};
    double Ji = stage_cost_.value(xi);
    if (settings_.acceleration_weight.size() != 0) {
      Ji += settings_.acceleration_weight.halfQuadratic(a_[i]);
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
  const KnotPoint xN{t + horizon, q_[N_], v_[N_], empty_, empty_, empty_};
  return J + terminal_cost_.value(xN);
}

void ForwardDynamicsOcp::predictState(const VectorX& x, const VectorX& U, double h,
                                      VectorX& x_next) {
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
  torque_.setZero();
  for (int k = 0; k < nu_; ++k) torque_[model_.actuated_dofs[k]] = U[k];
  return torque_;
}

}  // namespace idmpc
