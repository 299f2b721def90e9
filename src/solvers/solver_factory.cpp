#include "idmpc/solvers/solver_factory.hpp"

#include <algorithm>
#include <thread>

#include "idmpc/error.hpp"
#include "idmpc/ocp/forward_dynamics_shooting.hpp"
#include "idmpc/ocp/multiple_shooting.hpp"

namespace idmpc {

const char* solverKindName(SolverKind k) { return enumName(k, {"cgmres", "newton", "ipopt"}); }

SolverKind parseSolverKind(const std::string& s) {
  if (s == "cgmres") return SolverKind::CGmres;
  if (s == "newton") return SolverKind::Newton;
  if (s == "ipopt") return SolverKind::Ipopt;
  fail("unknown solver '", s, "' (use cgmres, newton or ipopt)");
}

namespace {

std::unique_ptr<ShootingProblem> multipleShooting(OcpProblem& ocp, int threads) {
  if (auto* id = dynamic_cast<InverseDynamicsOcp*>(&ocp)) return std::make_unique<MultipleShootingProblem>(*id);
  if (auto* fd = dynamic_cast<ForwardDynamicsOcp*>(&ocp)) {
    if (threads < 0) fail("makeMpcSolver: threads must be >= 0 (0: all cores), got ", threads);
    if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    return std::make_unique<ForwardDynamicsShootingProblem>(*fd, threads);
  }
  fail("makeMpcSolver: the Newton solver needs an InverseDynamicsOcp or a ForwardDynamicsOcp");
}

}  // namespace

MpcSolverStack makeMpcSolver(OcpProblem& ocp, const MpcSolverSettings& settings) {
  MpcSolverStack stack;
  if (settings.kind == SolverKind::Ipopt) {
    fail("makeMpcSolver: the Ipopt baseline is built by makeIpoptMpc (baselines/ipopt_mpc.hpp, idmpc::ipopt)");
  }
  if (settings.kind == SolverKind::CGmres) {
    auto solver = std::make_unique<CGmresSolver>(ocp, settings.cgmres);
    stack.cgmres = solver.get();
    stack.solver = std::move(solver);
  } else {
    stack.problem = multipleShooting(ocp, settings.threads);
    auto solver = std::make_unique<NewtonMpc>(*stack.problem, settings.newton);
    stack.newton = solver.get();
    stack.solver = std::move(solver);
  }
  return stack;
}

}  // namespace idmpc
