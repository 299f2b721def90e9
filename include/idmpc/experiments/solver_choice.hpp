#pragma once

// The solver settings the experiments share (docs/newton.md): the solver kind, the control
// period, the horizon (Tf and, for C/GMRES, its growth alpha; the Newton horizon is Tf,
// fixed), C/GMRES's forward-difference step, GMRES size and stabilisation, and the Newton
// iterations per update. The solver itself comes from solvers/solver_factory.hpp.

#include "idmpc/solvers/solver_factory.hpp"

namespace idmpc::experiments {

struct ExperimentSolver {
  SolverKind kind = SolverKind::CGmres;
  double sampling_period = 1e-3;
  double Tf = 1.0;
  double alpha = 1.0;
  double h = 1e-8;
  int kmax = 5;
  double zeta = 0.0;
  int newton_iterations = 1;
  int threads = 1;  ///< of the forward-dynamics multiple-shooting problem (MpcSolverSettings)
};

MpcSolverSettings experimentSolverSettings(const ExperimentSolver& e);

}  // namespace idmpc::experiments
