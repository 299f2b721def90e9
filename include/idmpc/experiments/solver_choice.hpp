#pragma once

// Which solver an experiment's controller runs (docs/newton.md): C/GMRES (the paper's) or the
// Newton-type real-time iteration on the multiple-shooting problem.

#include <memory>
#include <string>

#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/ocp/forward_dynamics_shooting.hpp"
#include "idmpc/ocp/multiple_shooting.hpp"
#include "idmpc/solvers/newton_mpc.hpp"

namespace idmpc::experiments {

enum class SolverKind { CGmres, Newton };
const char* solverKindName(SolverKind k);
/// "cgmres" or "newton"; anything else is an idmpc::Error.
SolverKind parseSolverKind(const std::string& s);

/// The Newton controller's parts over an InverseDynamicsOcp or a ForwardDynamicsOcp: the
/// multiple-shooting problem, the real-time iteration and the controller around it (which
/// must not outlive `ocp`).
struct NewtonController {
  std::unique_ptr<ShootingProblem> problem;
  std::unique_ptr<NewtonMpc> solver;
  std::unique_ptr<NmpcController> controller;
};

NewtonController makeNewtonController(InverseDynamicsOcp& ocp, const Model& model,
                                      const NewtonMpcSettings& newton, const NmpcSettings& nmpc);
/// The same with the experiments' Newton settings: the control period, the fixed horizon Tf
/// and `iterations` Newton steps per update, the rest NewtonMpcSettings' defaults.
NewtonController makeNewtonController(InverseDynamicsOcp& ocp, const Model& model,
                                      double sampling_period, double Tf, int iterations,
                                      const NmpcSettings& nmpc);
/// The forward-dynamics formulation under the same solver (ForwardDynamicsShootingProblem,
/// stage derivatives on `threads`, 0: all cores), with the experiments' Newton settings.
NewtonController makeNewtonController(ForwardDynamicsOcp& ocp, const Model& model,
                                      double sampling_period, double Tf, int iterations,
                                      const NmpcSettings& nmpc, int threads = 1);

}  // namespace idmpc::experiments
