#include "idmpc/experiments/solver_choice.hpp"

#include <algorithm>
#include <thread>
#include <utility>

#include "idmpc/error.hpp"

namespace idmpc::experiments {

const char* solverKindName(SolverKind k) { return enumName(k, {"cgmres", "newton"}); }

SolverKind parseSolverKind(const std::string& s) {
  if (s == "cgmres") return SolverKind::CGmres;
  if (s == "newton") return SolverKind::Newton;
  fail("unknown solver '", s, "' (use cgmres or newton)");
}

namespace {

NewtonMpcSettings experimentSettings(double sampling_period, double Tf, int iterations) {
  NewtonMpcSettings ns;
  ns.sampling_period = sampling_period;
  ns.Tf = Tf;
  ns.iterations = iterations;
  return ns;
}

NewtonController assemble(std::unique_ptr<ShootingProblem> problem, const Model& model,
                          const NewtonMpcSettings& newton, const NmpcSettings& nmpc) {
  NewtonController c;
  c.problem = std::move(problem);
  c.solver = std::make_unique<NewtonMpc>(*c.problem, newton);
  c.controller = std::make_unique<NmpcController>(*c.solver, model, nmpc);
  return c;
}

}  // namespace

NewtonController makeNewtonController(InverseDynamicsOcp& ocp, const Model& model,
                                      const NewtonMpcSettings& newton, const NmpcSettings& nmpc) {
  return assemble(std::make_unique<MultipleShootingProblem>(ocp), model, newton, nmpc);
}

NewtonController makeNewtonController(InverseDynamicsOcp& ocp, const Model& model,
                                      double sampling_period, double Tf, int iterations,
                                      const NmpcSettings& nmpc) {
  return makeNewtonController(ocp, model, experimentSettings(sampling_period, Tf, iterations), nmpc);
}

NewtonController makeNewtonController(ForwardDynamicsOcp& ocp, const Model& model,
                                      double sampling_period, double Tf, int iterations,
                                      const NmpcSettings& nmpc, int threads) {
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return assemble(std::make_unique<ForwardDynamicsShootingProblem>(ocp, threads), model,
                  experimentSettings(sampling_period, Tf, iterations), nmpc);
}

}  // namespace idmpc::experiments
