#pragma once

// The continuation/GMRES method (Ohtsuka, 2004) for NMPC. It tracks the solution U(t) of
// F(U, x, t) = 0 by solving, at every sampling time,
//   F_U Udot = -F_x xdot - F_t - zeta F                          (35)
// with forward differences of step h for the products (kmax + 3 residual evaluations per
// update: F, F at x + h xdot, the warm start and one per GMRES step), warm-started from the
// previous Udot, and then U += Udot dt (36). The
// horizon grows smoothly as T(t) = Tf (1 - exp(-alpha t)) (37, HorizonLaw). The solver sees
// only F and sizes (OcpProblem).

#include "idmpc/ocp/ocp_problem.hpp"
#include "idmpc/solvers/gmres.hpp"
#include "idmpc/solvers/horizon_law.hpp"
#include "idmpc/solvers/mpc_solver.hpp"

namespace idmpc {

struct CGmresSettings {
  double sampling_period = 1e-3;  // dt of (36), s
  double h = 1e-8;                // forward-difference step
  double zeta = 0.0;              // stabilisation; 0 means 1 / sampling_period
  int kmax = 5;                   // GMRES iterations per update
  HorizonLaw horizon{1.0, 1.0, 0.0};  // eq. (37): grows from T = 0
  Orthogonalization orthogonalization = Orthogonalization::Modified;  // of the Krylov basis
  // Newton-GMRES initialisation.
  int newton_max_iterations = 50;
  double newton_tolerance = 1e-8;
  int newton_kmax = 0;  // 0: the problem size
  // Divergence: the solution is declared lost when ||F|| exceeds this.
  double divergence_threshold = 1e8;
};

class CGmresSolver final : public MpcSolver {
 public:
  /// Throws idmpc::Error on invalid settings.
  CGmresSolver(OcpProblem& ocp, CGmresSettings settings);

  const CGmresSettings& settings() const { return settings_; }
  int dimU() const { return n_; }
  int dimX() const override { return ocp_.dimX(); }

  /// T(t) of eq. (37).
  double horizon(double t) const override;

  /// Newton-GMRES on F(U, x0, t0) = 0 from the guess U0 (empty: the current solution); sets
  /// the solution and Udot = 0.
  using MpcSolver::initialize;
  SolverStatus initialize(double t0, const VectorX& x0, const VectorX& U0) override;
  /// Sets the solution without solving (e.g. a known solution).
  void setSolution(const VectorX& U);

  /// One continuation step at the measured state x at time t: U(t + dt) = U + Udot dt.
  /// Never throws for numerical failure. On every failure status (NonFinite: F, Udot or the
  /// new U not finite; Diverged: ||F(U, x, t)|| above divergence_threshold at the start of the
  /// update) the solution is left as it was before the update, the last good one, and Udot
  /// is set to zero.
  SolverStatus update(double t, const VectorX& x) override;
  /// The problem's appliedTorque (eq. 33), at OcpProblem::predictState's state (eq. 34) when
  /// delay > 0.
  const VectorX& appliedTorque(const VectorX& x, double delay) override;

  const VectorX& solution() const { return U_; }
  const VectorX& solutionRate() const { return Udot_; }
  /// ||F(U, x, t)|| at the state and solution the last update started from.
  double residualNorm() const override { return residual_norm_; }
  /// The residual vector of the last update (at its start).
  const VectorX& residual() const { return F_; }
  int lastGmresIterations() const { return last_iterations_; }
  int lastIterations() const override { return last_iterations_; }
  /// ||b - A Udot|| / ||b|| of the last update's GMRES solve (how well Udot satisfies (35)).
  double lastGmresRelativeResidual() const { return last_gmres_relres_; }
  bool initialized() const override { return initialized_; }

 private:
  // One update (update() turns an idmpc::Error from the algorithms into a failure status).
  SolverStatus advance(double t, const VectorX& x);
  OcpProblem& ocp_;
  CGmresSettings settings_;
  int n_;
  bool initialized_ = false;
  Gmres gmres_;
  Gmres newton_gmres_;
  VectorX U_, Udot_, U_backup_, F_, Fxh_, b_, Utmp_, xh_, Ftmp_, dU_, x_app_;
  double residual_norm_ = 0.0;
  int last_iterations_ = 0;
  double last_gmres_relres_ = 0.0;
};

}  // namespace idmpc
