#include "idmpc/baselines/ipopt_mpc.hpp"

#include <cmath>
#include <utility>

#include "idmpc/error.hpp"

namespace idmpc {

IpoptMpc::IpoptMpc(const Model& model, IpoptMpcSettings settings)
    : settings_(std::move(settings)), nq_(model.nq), nx_(model.nq + model.nv), tau_(VectorX::Zero(model.nv)) {
  settings_.horizon.check("IpoptMpc");
  if (!(settings_.horizon.floor > 0.0)) fail("IpoptMpc: horizon.floor must be > 0, got ", settings_.horizon.floor);
}

IpoptMpc::IpoptMpc(InverseDynamicsOcp& ocp, IpoptMpcSettings settings) : IpoptMpc(ocp.model(), std::move(settings)) {
  multiple_ = std::make_unique<IpoptMultipleShooting>(ocp, settings_.ipopt);
}

IpoptMpc::IpoptMpc(ForwardDynamicsOcp& ocp, IpoptMpcSettings settings) : IpoptMpc(ocp.model(), std::move(settings)) {
  single_ = std::make_unique<IpoptNmpc>(ocp, settings_.ipopt);
}

IpoptMpc::~IpoptMpc() = default;

SolverStatus IpoptMpc::initialize(double, const VectorX& x0, const VectorX& U0) {
  if (x0.size() != nx_) fail("IpoptMpc::initialize: x0 has size ", x0.size(), ", expected ", nx_);
  if (single_) single_->setSolution(U0.size() == 0 ? VectorX(VectorX::Zero(single_->solution().size())) : U0);
  initialized_ = true;
  return SolverStatus::Ok;
}

SolverStatus IpoptMpc::update(double t, const VectorX& x) {
  if (!initialized_) return SolverStatus::NotInitialized;
  if (x.size() != nx_ || !x.allFinite() || !std::isfinite(t)) return SolverStatus::NonFinite;
  const double T = horizon(t);
  bool ok = false;
  if (single_) {
    const IpoptNmpcResult r = single_->solve(t, x, T);
    residual_norm_ = r.start_residual_norm;
    iterations_ = r.iterations;
    ok = r.status != IpoptNmpcStatus::Failed;
    if (ok) tau_ = single_->torque();
  } else {
    const IpoptMultipleShootingResult r = multiple_->solve(t, x, T);
    residual_norm_ = r.start_residual_norm;
    iterations_ = r.iterations;
    ok = r.status != IpoptNmpcStatus::Failed;
    if (ok) tau_ = multiple_->torque(x.head(nq_), x.tail(nx_ - nq_));  // eq. (33) at x
  }
  return ok ? SolverStatus::Ok : SolverStatus::NonFinite;
}

const VectorX& IpoptMpc::appliedTorque(const VectorX&, double delay) {
  if (delay != 0.0) {
    fail("IpoptMpc::appliedTorque: the Ipopt baseline has no delay compensation (eq. 34); got ", delay, " s");
  }
  return tau_;
}

std::unique_ptr<IpoptMpc> makeIpoptMpc(OcpProblem& ocp, const IpoptMpcSettings& settings) {
  if (auto* id = dynamic_cast<InverseDynamicsOcp*>(&ocp)) return std::make_unique<IpoptMpc>(*id, settings);
  if (auto* fd = dynamic_cast<ForwardDynamicsOcp*>(&ocp)) return std::make_unique<IpoptMpc>(*fd, settings);
  fail("makeIpoptMpc: Ipopt needs an InverseDynamicsOcp or a ForwardDynamicsOcp");
}

}  // namespace idmpc
