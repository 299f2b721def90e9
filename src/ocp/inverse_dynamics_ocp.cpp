#include "idmpc/ocp/inverse_dynamics_ocp.hpp"

#include <algorithm>
#include <cmath>

#include "idmpc/error.hpp"
#include "idmpc/ocp/horizon.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/util/memory.hpp"

namespace idmpc {

namespace {

InverseDynamicsOcpSettings checkedSettings(InverseDynamicsOcpSettings s) {
  checkHorizonSettings("InverseDynamicsOcp", s.N, s.terminal_ramp);
  return s;
}

}  // namespace

InverseDynamicsOcp::InverseDynamicsOcp(const Model& model,
                                       CostSum stage_cost,
                                       CostSum terminal_cost,
                                       InverseDynamicsOcpSettings settings,
                                       EqualityConstraints constraints,
                                       InequalityConstraints inequalities)
    : model_(model),
      settings_(checkedSettings(std::move(settings))),
      N_(settings_.N),
      // Every declared contact active at every stage until the user changes the schedule.
      schedule_(model, settings_.contacts, N_),
      stage_(model, std::move(stage_cost), std::move(constraints), schedule_.frameForces(),
             settings_.baumgarte, settings_.derivatives, std::move(inequalities), settings_.barrier),
      terminal_(model, std::move(terminal_cost), settings_.terminal_ramp),
      terminal_data_(terminal_.createData()),
      scratch_(stage_.createData()),
      terminal_ws_(terminal_.createWorkspace()),
      traj_(model, N_),
      costates_(model.nv) {
  // Refused before the stages are allocated: one stage's measured bytes times N
  // (docs/layers.md, "Threads").
  checkStageMemory(
      "InverseDynamicsOcp", "the stage data", N_, bytesOf([&] { return stage_.createData(); }));
  data_.reserve(static_cast<size_t>(N_));
  for (int i = 0; i < N_; ++i) data_.push_back(stage_.createData());
  const int nv = model.nv;
  tmp_nv_ = VectorX::Zero(nv);
  applied_ = VectorX::Zero(nv);
  torque_ = VectorX::Zero(nv);
  // At most the cores and the stages (docs/layers.md, "Threads").
  const int threads = teamSize(settings_.threads, N_);
  for (int k = 0; k < threads; ++k) ws_.push_back(stage_.createWorkspace());
  if (threads > 1) pool_ = std::make_unique<ParallelFor>(threads);
}

void InverseDynamicsOcp::checkSizes(const VectorX& x, const VectorX& U, const char* function) const {
  OcpProblem::checkSizes(x, U, "InverseDynamicsOcp", function);
}

void InverseDynamicsOcp::checkInputs(const VectorX& x, const VectorX& U) const { checkFinite(x, U, "InverseDynamicsOcp"); }

// The rollout (31)-(32) with a_i from U; f_i from U with the inactive contacts' slots zeroed.
void InverseDynamicsOcp::rollout(const VectorX& x, double dtau, const VectorX& U) {
  auto acceleration = [&](int i, const VectorX&, const VectorX&) -> const VectorX& {
    stage_.loadVariables(schedule_, i, stageVector(U, i), data_[i]);
    return data_[i].a;
  };
  idmpc::rollout(model_, x, dtau, acceleration, traj_, tmp_nv_);
}

void InverseDynamicsOcp::evaluateStage(int i, double ti, const VectorX& U, StageWorkspace& w) {
  data_[i].t = ti;
  stage_.evaluate(schedule_, i, traj_.q[i], traj_.v[i], stageVector(U, i), w, data_[i]);
  // The costate recursion's products over the interval (q_i, q_{i+1}), here where the stages
  // run in parallel rather than in the sequential recursion.
  computeIntervalMaps(model_, i, traj_);
}

void InverseDynamicsOcp::residual(double t, const VectorX& x, double horizon, const VectorX& U,
                                  VectorX& F) {
  checkSizes(x, U, "residual");
  const StageLayout& L = stage_.layout();
  const double dtau = horizon / N_;
  rollout(x, dtau, U);
  if (pool_) {
    pool_->run(N_, [&](int i, int thread) { evaluateStage(i, t + i * dtau, U, ws_[thread]); });
  } else {
    for (int i = 0; i < N_; ++i) evaluateStage(i, t + i * dtau, U, ws_[0]);
  }
  // Terminal conditions of the costate recursion, then the stages backward: the rows of
  // stage i read gamma_{i+1}.
  terminal_.gradient(t + horizon, horizon, traj_.q[N_], traj_.v[N_], terminal_ws_, terminal_data_);
  costates_.terminal(model_, traj_, terminal_data_.g.q, terminal_data_.g.v);
  F.resize(dimU());
  for (int i = N_ - 1; i >= 0; --i) {
    stage_.rows(schedule_, i, data_[i], costates_.gamma(), stageVector(U, i), F.segment(i * L.size, L.size));
    if (i == 0) break;
    // g.q, g.v hold L_x + ID_x^T beta_i + Psi_x^T eta_i + C_x^T mu_i.
    costates_.step(model_, traj_, i, dtau, data_[i].g.q, data_[i].g.v);
  }
}

double InverseDynamicsOcp::augmentedCost(double t, const VectorX& x, double horizon,
                                         const VectorX& U) {
  checkSizes(x, U, "augmentedCost");
  const double dtau = horizon / N_;
  rollout(x, dtau, U);
  double J = 0.0;
  for (int i = 0; i < N_; ++i) {
    data_[i].t = t + i * dtau;
    J += stage_.augmentedCost(schedule_, i, traj_.q[i], traj_.v[i], stageVector(U, i), ws_[0], data_[i]) * dtau;
  }
  return J + terminal_.value(t + horizon, horizon, traj_.q[N_], traj_.v[N_], terminal_ws_, terminal_data_);
}

void InverseDynamicsOcp::predictState(const VectorX& x, const VectorX& U, double h,
                                      VectorX& x_next) {
  checkSizes(x, U, "predictState");
  const int nq = model_.nq, nv = model_.nv;
  x_next.resize(nq + nv);
  tmp_nv_ = h * x.tail(nv);
  integrate(model_, x.head(nq), tmp_nv_, x_next.head(nq));
  x_next.tail(nv) = x.tail(nv) + h * U.segment(stage_.layout().a, nv);
}

const VectorX& InverseDynamicsOcp::torque(const Eigen::Ref<const VectorX>& q,
                                          const Eigen::Ref<const VectorX>& v, const VectorX& U) {
  if (q.size() != model_.nq || v.size() != model_.nv || U.size() != dimU()) {
    fail("InverseDynamicsOcp::torque: q, v, U have ", q.size(), ", ", v.size(), ", ", U.size(),
         " entries (expected ", model_.nq, ", ", model_.nv, ", ", dimU(), ")");
  }
  stage_.loadVariables(schedule_, 0, stageVector(U, 0), scratch_);
  stage_.torque(q, v, ws_[0], scratch_, torque_);
  return torque_;
}

void InverseDynamicsOcp::setDisturbance(const VectorX& d) { stage_.setDisturbance(d); }

const VectorX& InverseDynamicsOcp::appliedTorque(const VectorX& x, const VectorX& U) {
  checkSizes(x, U, "appliedTorque");
  applied_ = torque(x.head(model_.nq), x.tail(model_.nv), U);
  for (int k : model_.passive_dofs) applied_[k] = 0.0;
  return applied_;
}

ResidualNorms InverseDynamicsOcp::residualNorms(const VectorX& F) const {
  ResidualNorms n;
  double total = 0.0, baum = 0.0, passive = 0.0;
  for (int i = 0; i < N_; ++i) {
    const StageLayout& L = stage_.layout();
    const int off = i * L.size;
    baum += F.segment(off + L.eta, L.neta).squaredNorm();
    passive += F.segment(off + L.nu, L.nnu).squaredNorm();
  }
  total = F.squaredNorm();
  n.total = std::sqrt(total);
  n.baumgarte = std::sqrt(baum);
  n.without_baumgarte = std::sqrt(std::max(0.0, total - baum));
  n.passive = std::sqrt(passive);
  return n;
}

double InverseDynamicsOcp::maxContactError() const {
  double e = 0.0;
  for (int i = 0; i < N_; ++i) e = std::max(e, data_[i].psi.norm());
  return e;
}

}  // namespace idmpc
