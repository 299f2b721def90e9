#include "idmpc/experiments/chain_problem.hpp"

#include "idmpc/ocp/forward_dynamics_ocp.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"

namespace idmpc::experiments {

std::unique_ptr<OcpProblem> makeChainProblem(const Model& model, const VectorX& q_ref,
                                             const ChainProblemSettings& s) {
  const bool fd = s.forward_dynamics;
  const auto q = std::make_shared<ConfigurationResidual>(model, Reference(q_ref));
  const auto v = std::make_shared<VariableResidual>(KnotVariable::Velocity, model.nv);
  CostSum stage, terminal;
  stage.add("configuration", q, Weight::scaledIdentity(model.nq, s.Qq));
  stage.add("velocity", v, Weight::scaledIdentity(model.nv, s.Qv));
  if (!fd) {
    stage.add("acceleration", std::make_shared<VariableResidual>(KnotVariable::Acceleration, model.nv),
              Weight::scaledIdentity(model.nv, s.Qa));
  }
  const int nu = fd ? model.nactuated() : model.nv;
  stage.add("torque", std::make_shared<VariableResidual>(KnotVariable::Torque, nu), Weight::scaledIdentity(nu, s.R));
  terminal.add("configuration", q, Weight::scaledIdentity(model.nq, s.Qq));
  terminal.add("velocity", v, Weight::scaledIdentity(model.nv, s.Qv));
  const DerivativeMode mode =
      s.derivatives_vjp ? DerivativeMode::VectorJacobian : DerivativeMode::FullMatrix;
  InequalityConstraints limits;
  if (s.torque_limit != 0.0) limits.push_back(std::make_shared<TorqueLimits>(model, s.torque_limit));
  if (s.velocity_limits) limits.push_back(std::make_shared<JointVelocityLimits>(model));
  if (fd) {
    ForwardDynamicsOcpSettings fs;
    fs.N = s.N;
    fs.acceleration_weight = Weight::scaledIdentity(model.nv, s.Qa);
    fs.derivatives = mode;
    fs.barrier = s.barrier;
    return std::make_unique<ForwardDynamicsOcp>(model, stage, terminal, fs, EqualityConstraints{}, limits);
  }
  InverseDynamicsOcpSettings is;
  is.N = s.N;
  is.derivatives = mode;
  is.threads = s.threads;
  is.barrier = s.barrier;
  return std::make_unique<InverseDynamicsOcp>(model, stage, terminal, is, EqualityConstraints{}, limits);
}

}  // namespace idmpc::experiments
