#pragma once

// What NmpcController needs of a solver (docs/newton.md, "One solver interface"): one update
// per control period at the measured state, the torque of its solution, and how well it
// solved. CGmresSolver and NewtonMpc implement it.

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
