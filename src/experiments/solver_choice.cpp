#include "idmpc/experiments/solver_choice.hpp"

namespace idmpc::experiments {

MpcSolverSettings experimentSolverSettings(const ExperimentSolver& e) {
  MpcSolverSettings s;
  s.kind = e.kind;
  s.cgmres.sampling_period = e.sampling_period;
  s.cgmres.h = e.h;
  s.cgmres.kmax = e.kmax;
  s.cgmres.zeta = e.zeta;
  s.cgmres.horizon.Tf = e.Tf;
  s.cgmres.horizon.alpha = e.alpha;
  s.newton.sampling_period = e.sampling_period;
  s.newton.horizon.Tf = e.Tf;
  s.newton.iterations = e.newton_iterations;
  s.threads = e.threads;
  return s;
}

}  // namespace idmpc::experiments
