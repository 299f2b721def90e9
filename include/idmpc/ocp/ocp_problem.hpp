#pragma once

#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

/// What a solver sees of an optimal control problem: the residual F(U, x, t) of the
/// optimality conditions and the sizes. x = [q; v] (nq + nv).
class OcpProblem {
 public:
  virtual ~OcpProblem() = default;
  /// Size of U and of F.
  virtual int dimU() const = 0;
  virtual int dimX() const = 0;
  /// F(U, x, t) over the horizon of length `horizon` (>= 0). F: dimU().
  virtual void residual(double t, const VectorX& x, double horizon, const VectorX& U,
                        VectorX& F) = 0;
  /// x (+) h xdot: the state after a step h along the current solution (on the manifold).
  virtual void predictState(const VectorX& x, const VectorX& U, double h, VectorX& x_next) = 0;
  /// The generalized torque (nv) to apply at state x for the solution U: eq. (33) for the
  /// inverse-dynamics formulation, S^T u_0 for the forward one.
  virtual const VectorX& appliedTorque(const VectorX& x, const VectorX& U) = 0;
  /// The inequality rows g (>= 0 feasible) of stage i at the last residual evaluation, as
  /// ShootingProblem::inequalityValues gives them for the multiple-shooting problem.
  virtual const VectorX& inequalityValues(int i) const = 0;

 protected:
  /// Throws idmpc::Error naming `problem` and `function` if x or U has the wrong size.
  void checkSizes(const VectorX& x, const VectorX& U, const char* problem, const char* function) const;
  /// The same, and also for a non-finite entry.
  void checkFinite(const VectorX& x, const VectorX& U, const char* problem) const;
};

}  // namespace idmpc
