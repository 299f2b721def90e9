#include "idmpc/ocp/forward_dynamics_ocp.hpp"

#include <cmath>
#include <utility>

#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/ocp/horizon.hpp"
#include "idmpc/util/memory.hpp"

namespace idmpc {

namespace {

ForwardDynamicsOcpSettings checkedSettings(ForwardDynamicsOcpSettings s, const Model& model) {
  checkHorizonSettings("ForwardDynamicsOcp", s.N, s.terminal_ramp);
  if (s.acceleration_weight.size() != 0 && s.acceleration_weight.size() != model.nv) {
    fail("ForwardDynamicsOcp: acceleration weight has size ", s.acceleration_weight.size(),
         ", the model has nv = ", model.nv);
  }
  return s;
}

}  // namespace

ForwardDynamicsOcp::ForwardDynamicsOcp(const Model& model,
                                       CostSum stage_cost,
                                       CostSum terminal_cost,
                                       ForwardDynamicsOcpSettings settings,
                                       EqualityConstraints constraints,
                                       InequalityConstraints inequalities)
    : model_(model),
      settings_(checkedSettings(std::move(settings), model)),
      N_(settings_.N),
      stage_(model, std::move(stage_cost), std::move(constraints), settings_.derivatives, std::move(inequalities),
             settings_.barrier),
      terminal_(model, std::move(terminal_cost), settings_.terminal_ramp),
      terminal_data_(terminal_.createData()),
      terminal_ws_(terminal_.createWorkspace()),
      data_predict_(model),
      traj_(model, N_),
      costates_(model.nv) {
  nu_ = stage_.nu();
  m_ = stage_.m();
  stage_size_ = stage_.size();
  // Refused before the stages are allocated: one stage's measured bytes times N
  // (docs/layers.md, "Threads").
  checkStageMemory("ForwardDynamicsOcp", "the stage data and ABA workspaces", N_, bytesOf([&] {
                     return std::make_pair(stage_.createData(), stage_.createWorkspace());
                   }));
  data_.reserve(static_cast<size_t>(N_));
  ws_.reserve(static_cast<size_t>(N_));
  for (int i = 0; i < N_; ++i) {
    data_.push_back(stage_.createData());
    ws_.push_back(stage_.createWorkspace());
  }
  tmp_nv_ = wdq_ = wdv_ = wdtau_ = Qa_a_ = Qa_a_prev_ = hq_ = hv_ = torque_ = VectorX::Zero(model.nv);
}

int ForwardDynamicsOcp::stageOffset(const VectorX& U, int i) const {
  if (U.size() != dimU()) fail("ForwardDynamicsOcp: the vector has ", U.size(), " entries, dimU = ", dimU());
  if (i < 0 || i >= N_) fail("ForwardDynamicsOcp: stage ", i, " out of range (N = ", N_, ")");
  return i * stage_size_;
}

void ForwardDynamicsOcp::checkSizes(const VectorX& x, const VectorX& U, const char* function) const {
  OcpProblem::checkSizes(x, U, "ForwardDynamicsOcp", function);
}

void ForwardDynamicsOcp::checkInputs(const VectorX& x, const VectorX& U) const { checkFinite(x, U, "ForwardDynamicsOcp"); }

// The rollout (31)-(32) with a_i = FD(q_i, v_i, S^T u_i) by ABA, each stage on its own data
// so that the residual's vector-Jacobian products reuse its factorisation.
void ForwardDynamicsOcp::rollout(const VectorX& x, double dtau, const VectorX& U) {
  auto acceleration = [&](int i, const VectorX& q, const VectorX& v) -> const VectorX& {
    return stage_.acceleration(q, v, U.segment(i * stage_size_, stage_size_), ws_[i], data_[i]);
  };
  idmpc::rollout(model_, x, dtau, acceleration, traj_, tmp_nv_);
  for (int i = 0; i < N_; ++i) computeIntervalMaps(model_, i, traj_);
}

const VectorX& ForwardDynamicsOcp::a(int i) const { return data_.at(static_cast<size_t>(i)).a; }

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
  terminal_.gradient(t + horizon, horizon, traj_.q[N_], traj_.v[N_], terminal_ws_, terminal_data_);
  costates_.terminal(model_, traj_, terminal_data_.g.q, terminal_data_.g.v);
  if (penalty) {
    Qa.apply(a(N_ - 1), Qa_a_);
    costates_.gamma() += Qa_a_;
  }
  for (int i = N_ - 1; i >= 0; --i) {
    const auto Ui = U.segment(i * stage_size_, stage_size_);
    StageData& d = data_[i];
    d.t = t + i * dtau;
    stage_.evaluate(traj_.q[i], traj_.v[i], Ui, ws_[i], d);
    // The u row of stage i (Appendix B, with gamma_{i+1}), then the constraint rows.
    stage_.rows(traj_.q[i], traj_.v[i], ws_[i], d, costates_.gamma(), F.segment(i * stage_size_, stage_size_),
                wdq_, wdv_, wdtau_);
    if (i == 0) break;
    // The costates with h_x = L_x + FD_x^T gamma_{i+1}, and the penalty (40) of the two
    // intervals around v_i: dtau (dLa/dv-(v_i, v_{i+1}) + dLa/dv+(v_{i-1}, v_i))
    // = Q_a a_{i-1} - Q_a a_i.
    hq_ = d.g.q + wdq_;
    hv_ = d.g.v + wdv_;
    costates_.step(model_, traj_, i, dtau, hq_, hv_);
    if (penalty) {
      Qa.apply(d.a, Qa_a_);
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
    StageData& d = data_[i];
    d.t = t + i * dtau;
    double Ji = stage_.value(traj_.q[i], traj_.v[i], U.segment(i * stage_size_, stage_size_), ws_[i], d);
    if (settings_.acceleration_weight.size() != 0) Ji += settings_.acceleration_weight.halfQuadratic(d.a);
    J += Ji * dtau;
  }
  return J + terminal_.value(t + horizon, horizon, traj_.q[N_], traj_.v[N_], terminal_ws_, terminal_data_);
}

void ForwardDynamicsOcp::predictState(const VectorX& x, const VectorX& U, double h,
                                      VectorX& x_next) {
  checkSizes(x, U, "predictState");
  const int nq = model_.nq, nv = model_.nv;
  x_next.resize(nq + nv);
  const VectorX& tau = torque(U);
  tmp_nv_ = x.tail(nv);
  const VectorX& a = aba(model_, data_predict_, x.head(nq), tmp_nv_, tau);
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
