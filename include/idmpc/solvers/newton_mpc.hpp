#pragma once

// NMPC by the real-time iteration of the Newton-type solver (docs/newton.md, "Real-time
// iteration"): at every control update the previous solution is shifted to the new time
// (interpolated on the new knot times), then a fixed number of Newton iterations (default
// one, full steps, Gauss-Newton Hessians) runs from it at the measured state; the torque is
// that of the first stage (eq. 33), at the state eq. (34) predicts for a delay. Fits
// NmpcController as CGmresSolver does (MpcSolver).

#include "idmpc/ocp/shooting_problem.hpp"
#include "idmpc/solvers/horizon_law.hpp"
#include "idmpc/solvers/mpc_solver.hpp"
#include "idmpc/solvers/newton_solver.hpp"

namespace idmpc {

struct NewtonMpcSettings {
  double sampling_period = 1e-3;  // s, the controller's period (documents the shift)
  /// Eq. (37). alpha = 0 (the default): the fixed horizon Tf, since a Newton solve needs no
  /// growing horizon to start from a known solution; with alpha > 0 the floor keeps the
  /// problem's length positive.
  HorizonLaw horizon{1.0, 0.0, 1e-3};
  int iterations = 1;        // Newton iterations per update
  bool line_search = false;  // in the updates (the initialisation always searches)
  HessianMode hessian = HessianMode::GaussNewton;  // in the updates
  /// Of initialize(), and the updates' barrier parameter (`barrier`, docs/inequalities.md):
  /// the initialisation stops at it unless barrier_min is set.
  NewtonSettings initialization;
  /// The solution is declared lost when the KKT residual at the start of an update exceeds it.
  double divergence_threshold = 1e8;
};

class NewtonMpc final : public MpcSolver {
 public:
  /// Throws idmpc::Error on invalid settings. The problem must outlive the solver.
  NewtonMpc(ShootingProblem& problem, NewtonMpcSettings settings);

  const NewtonMpcSettings& settings() const { return settings_; }
  int dimX() const override { return problem_.model().nq + problem_.model().nv; }
  bool initialized() const override { return initialized_; }
  double horizon(double t) const override;

  /// The offline solve (NewtonSolver::solve with settings.initialization) at (t0, x0) from
  /// the guess z0; sets the solution whatever the status.
  SolverStatus initialize(double t0, const VectorX& x0, const ShootingIterate& z0);
  /// The same from the single-shooting guess U0 (ShootingProblem::iterateFromU), or from x0
  /// held at every knot when U0 is empty.
  using MpcSolver::initialize;
  SolverStatus initialize(double t0, const VectorX& x0, const VectorX& U0) override;

  SolverStatus update(double t, const VectorX& x) override;
  const VectorX& appliedTorque(const VectorX& x, double delay) override;
  double residualNorm() const override { return residual_norm_; }
  int lastIterations() const override { return newton_.iterations(); }

  const ShootingIterate& solution() const { return z_; }
  /// The solution as the single-shooting problem's U (ShootingProblem::toU), for
  /// comparisons with C/GMRES and its residual F.
  const VectorX& solutionU();
  const NewtonSolver& newton() const { return newton_; }
  ShootingProblem& problem() { return problem_; }

 private:
  void shift(double t);
  SolverStatus fail(SolverStatus s);

  ShootingProblem& problem_;
  NewtonMpcSettings settings_;
  NewtonSolver newton_;
  ShootingIterate z_, backup_, shifted_;
  LqSolution multipliers_backup_, shifted_multipliers_;
  double t_ = 0.0, residual_norm_ = 0.0;
  bool initialized_ = false;
  VectorX U_;
};

}  // namespace idmpc
