#pragma once

// What NmpcController needs of a solver (docs/newton.md, "One solver interface"): an offline
// solve to start from, one update per control period at the measured state, the torque of its
// solution, and how well it solved. CGmresSolver and NewtonMpc implement it; a new solver is
// one class that does (tests/mpc/test_solver_double.cpp shows one in a closed loop).

#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

enum class SolverStatus { Ok, NotInitialized, NotConverged, NonFinite, Diverged };

const char* solverStatusName(SolverStatus s);

class MpcSolver {
 public:
  virtual ~MpcSolver() = default;
  /// The size of the state x = [q; v].
  virtual int dimX() const = 0;
  virtual bool initialized() const = 0;
  /// The offline solve at (t0, x0) that makes the solver ready for update(), from the guess U0
  /// in the single-shooting layout of OcpProblem (U = [w_0 .. w_{N-1}], docs/stage_model.md).
  /// An empty U0 is the solver's own guess: CGmresSolver's current solution (zero at
  /// construction), NewtonMpc's state x0 held at every knot. The solution is set whatever the
  /// status. Throws idmpc::Error for wrong sizes.
  virtual SolverStatus initialize(double t0, const VectorX& x0, const VectorX& U0) = 0;
  SolverStatus initialize(double t0, const VectorX& x0) { return initialize(t0, x0, VectorX()); }
  /// The horizon length at time t (eq. 37).
  virtual double horizon(double t) const = 0;
  /// One update at the measured state x at time t. Never throws for numerical failure: on a
  /// failure status (NonFinite, Diverged) the solution stays the last good one.
  virtual SolverStatus update(double t, const VectorX& x) = 0;
  /// Eq. (33) of the current solution at the state x, with the passive entries zero (what the
  /// actuators can apply); after `delay` > 0 seconds, at the state eq. (34) predicts. nv
  /// entries, valid until the next call.
  virtual const VectorX& appliedTorque(const VectorX& x, double delay) = 0;
  /// The optimality residual at the start of the last update: ||F|| for C/GMRES, the KKT
  /// residual (infinity norm) for Newton.
  virtual double residualNorm() const = 0;
  /// The inner iterations of the last update: GMRES's, or Newton's.
  virtual int lastIterations() const = 0;
};

}  // namespace idmpc
