#pragma once

// The MPC solver of a problem, chosen apart from the formulation (docs/newton.md, "One solver
// interface"): C/GMRES drives the single-shooting residual F(U, x, t) of either formulation;
// the Newton real-time iteration runs on the formulation's multiple-shooting problem. Either
// way the result is an MpcSolver, which is all NmpcController sees.

#include <memory>
#include <string>

#include "idmpc/ocp/ocp_problem.hpp"
#include "idmpc/ocp/shooting_problem.hpp"
#include "idmpc/solvers/cgmres_solver.hpp"
#include "idmpc/solvers/newton_mpc.hpp"

namespace idmpc {

/// The library's two solvers, and the Ipopt baseline: an MpcSolver too (IpoptMpc), built by
/// the optional idmpc::ipopt library (baselines/ipopt_mpc.hpp: makeIpoptMpc), not here.
enum class SolverKind { CGmres, Newton, Ipopt };

const char* solverKindName(SolverKind k);
/// "cgmres", "newton" or "ipopt"; anything else is an idmpc::Error that lists them.
SolverKind parseSolverKind(const std::string& s);

struct MpcSolverSettings {
  SolverKind kind = SolverKind::CGmres;
  CGmresSettings cgmres;     ///< used when kind is CGmres
  NewtonMpcSettings newton;  ///< used when kind is Newton
  /// Threads of the forward-dynamics multiple-shooting problem's stage derivatives (0: all
  /// cores; the inverse-dynamics problem has its own, InverseDynamicsOcpSettings::threads).
  int threads = 1;
};

/// A solver and what it owns. The problem it was made for must outlive it.
struct MpcSolverStack {
  std::unique_ptr<ShootingProblem> problem;  ///< the multiple-shooting problem (Newton only)
  std::unique_ptr<MpcSolver> solver;
  CGmresSolver* cgmres = nullptr;  ///< the solver, when it is C/GMRES
  NewtonMpc* newton = nullptr;     ///< the solver, when it is Newton
};

/// The solver `settings.kind` for `ocp`. Under Newton, ocp must be an InverseDynamicsOcp
/// (MultipleShootingProblem) or a ForwardDynamicsOcp (ForwardDynamicsShootingProblem);
/// another OcpProblem is an idmpc::Error, as are settings out of range and SolverKind::Ipopt.
MpcSolverStack makeMpcSolver(OcpProblem& ocp, const MpcSolverSettings& settings);

}  // namespace idmpc
