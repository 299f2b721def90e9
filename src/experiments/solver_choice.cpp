#include "idmpc/experiments/solver_choice.hpp"

#include "idmpc/error.hpp"

namespace idmpc::experiments {

const char* solverKindName(SolverKind k) { return enumName(k, {"cgmres", "newton"}); }

SolverKind parseSolverKind(const std::string& s) {
  if (s == "cgmres") return SolverKind::CGmres;
  if (s == "newton") return SolverKind::Newton;
  fail("unknown solver '", s, "' (use cgmres or newton)");
}

NewtonController makeNewtonController(InverseDynamicsOcp& ocp, const Model& model,
                                      const NewtonMpcSettings& newton, const NmpcSettings& nmpc) {
  NewtonController c;
  c.problem = std::make_unique<MultipleShootingProblem>(ocp);
  c.solver = std::make_unique<NewtonMpc>(*c.problem, newton);
  c.controller = std::make_unique<NmpcController>(*c.solver, model, nmpc);
  return c;
}

NewtonController makeNewtonController(InverseDynamicsOcp& ocp, const Model& model,
                                      double sampling_period, double Tf, int iterations,
                                      const NmpcSettings& nmpc) {
  NewtonMpcSettings ns;
  ns.sampling_period = sampling_period;
  ns.Tf = Tf;
  ns.iterations = iterations;
  return makeNewtonController(ocp, model, ns, nmpc);
}

}  // namespace idmpc::experiments
