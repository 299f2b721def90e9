#pragma once

// A Newton-type solver for the multiple-shooting problem (docs/newton.md): per iteration the
// problem's linearisation (Gauss-Newton Hessian of the costs; the constraints' second
// derivatives left out), its LQ subproblem solved by the Riccati recursion in O(N), and a
// backtracking line search on the l1 merit function phi(z) = J(z) + rho ||c(z)||_1, with
// rho kept above the largest multiplier so that the Newton direction descends. Inequality
// terms are enforced by a primal-dual interior point method (docs/inequalities.md): slacks
// and duals per stage, condensed per stage into the LQ subproblem, the barrier term in the
// merit function, the fraction-to-the-boundary rule on both steps, and a monotone decrease
// of the barrier parameter in solve().

#include <vector>

#include "idmpc/ocp/shooting_problem.hpp"
#include "idmpc/solvers/cgmres_solver.hpp"
#include "idmpc/solvers/riccati.hpp"

namespace idmpc {

struct NewtonSettings {
  int max_iterations = 100;     // of solve()
  double kkt_tolerance = 1e-9;  // solve() stops when the KKT residual is below it
  double armijo = 1e-4;         // sufficient decrease of the merit function
  double backtracking = 0.5;    // step reduction per trial
  double min_step = 1e-6;       // below it the line search gives up (NotConverged)
  double penalty_margin = 1.5;  // rho = margin * max |multiplier| (never decreasing)
  double regularization = 0.0;  // added to the diagonal of every stage Hessian (Qww)
  /// The stage Hessians (see HessianMode). With LagrangianDifferences an iteration whose
  /// Riccati recursion fails (a Hessian not positive definite, far from the solution) is
  /// redone with GaussNewton.
  HessianMode hessian = HessianMode::GaussNewton;
  // The interior point (docs/inequalities.md; none of it matters without inequality terms).
  /// The barrier parameter of the real-time iteration (iterate()), and solve()'s first.
  double barrier = 1e-3;
  /// solve()'s smallest barrier parameter; 0: kkt_tolerance / 10.
  double barrier_min = 0.0;
  /// solve() decreases the barrier to max(barrier_min, min(barrier_decrease mu,
  /// mu^barrier_superlinear)) once the barrier problem's KKT residual is below
  /// barrier_kappa mu (Fiacco and McCormick's monotone rule, as Ipopt's).
  double barrier_decrease = 0.2;
  double barrier_superlinear = 1.5;
  double barrier_kappa = 10.0;
  /// The fraction-to-the-boundary rule: s + alpha ds >= (1 - tau) s, the same for the duals
  /// and for the values g of the feasible affine rows (docs/inequalities.md, "Affine rows").
  double fraction_to_boundary = 0.995;
};

class NewtonSolver {
 public:
  /// Throws idmpc::Error on invalid settings. The problem must outlive the solver.
  NewtonSolver(ShootingProblem& problem, NewtonSettings settings);

  const NewtonSettings& settings() const { return settings_; }

  /// Newton iterations with the line search from z (updated in place) for the initial state
  /// x at time t and the horizon length `horizon`, until the KKT residual is below
  /// kkt_tolerance (Ok), max_iterations (NotConverged), a failed line search or Riccati
  /// factorisation (NotConverged), or a non-finite value (NonFinite). On failure z is the
  /// last iterate that was accepted.
  SolverStatus solve(double t, const VectorX& x, double horizon, ShootingIterate& z);
  /// `iterations` Newton iterations from z with the Hessians of `hessian`, full steps or with
  /// the line search, and no convergence test: the real-time iteration. Returns Ok,
  /// NotConverged (a Riccati recursion or the line search failed: that iteration left z as it
  /// was) or NonFinite. kktHistory() holds the residual at the start of each iteration.
  SolverStatus iterate(double t, const VectorX& x, double horizon, ShootingIterate& z,
                       int iterations, bool line_search, HessianMode hessian);

  /// The KKT residual (infinity norm of the Lagrangian's gradient and the equalities, with the
  /// multipliers of the last LQ solution; with inequalities also of g - s and of the barrier
  /// problem's complementarity s lambda - barrier) of each iteration of the last solve(), at
  /// its start.
  const std::vector<double>& kktHistory() const { return kkt_history_; }
  double kktResidual() const { return kkt_history_.empty() ? 0.0 : kkt_history_.back(); }
  int iterations() const { return iterations_; }
  /// The iterations of the last solve() that fell back to Gauss-Newton Hessians (see
  /// NewtonSettings::hessian).
  int gaussNewtonFallbacks() const { return fallbacks_; }
  /// The step length of each iteration of the last solve().
  const std::vector<double>& stepHistory() const { return step_history_; }
  /// The multipliers of the last LQ solution (lambda: state equations and x_0, mu: stages).
  const LqSolution& multipliers() const { return multipliers_; }
  /// The LQ step of the last iteration (increments and the QP's multipliers).
  const LqSolution& step() const { return step_; }
  LqSolution& multipliers() { return multipliers_; }

  /// The KKT residual of a linearisation with given multipliers (see kktHistory), without
  /// the inequalities' rows.
  double kktResidual(const LqProblem& lq, const LqSolution& multipliers);
  /// The same for a linearisation at z (dtau: its stage length) of a problem with inequality
  /// terms: the stationarity with z's duals (docs/inequalities.md, "KKT residual").
  double kktResidual(const LqProblem& lq, const LqSolution& multipliers, const ShootingIterate* z, double dtau);
  /// The inequalities' rows of the KKT residual at z after a linearisation: max |g - s| and
  /// max |s lambda - barrier| (0 without inequalities).
  double inequalityResidual(const ShootingIterate& z) const;
  /// The barrier parameter of the last iteration.
  double barrier() const { return problem_.barrier(); }
  /// The interior point's step of the last iteration: ds and dlambda per stage.
  const std::vector<VectorX>& slackStep() const { return ds_; }
  const std::vector<VectorX>& dualStep() const { return ddual_; }

 private:
  double lineSearch(double t, const VectorX& x, double horizon, ShootingIterate& z);
  void updateMultipliers(double alpha);
  void interiorPointStep(const ShootingIterate& z);
  void moveInequalities(const ShootingIterate& z, double alpha, ShootingIterate& out) const;
  double merit(const ShootingProblem::Evaluation& e) const { return e.cost + e.barrier + rho_ * e.violation; }
  bool step(double t, const VectorX& x, double horizon, const ShootingIterate& z, HessianMode hessian);
  SolverStatus iteration(double t, const VectorX& x, double horizon, ShootingIterate& z,
                         bool line_search, HessianMode hessian, double& kkt);
  SolverStatus measure(double t, const VectorX& x, double horizon, const ShootingIterate& z, double& kkt);
  SolverStatus advance(double t, const VectorX& x, double horizon, ShootingIterate& z, bool line_search,
                       HessianMode hessian);

  ShootingProblem& problem_;
  NewtonSettings settings_;
  LqProblem lq_, gauss_newton_;
  LqSolution step_, multipliers_;
  RiccatiRecursion riccati_;
  ShootingIterate trial_;
  VectorX rx_, rw_;  // kktResidual's scratch
  // The interior point's step (ds, dlambda), its largest step lengths, and scratch.
  std::vector<VectorX> ds_, ddual_;
  VectorX dy_, cy_, ci_;
  double alpha_primal_ = 1.0, alpha_dual_ = 1.0;
  double rho_ = 0.0;
  int iterations_ = 0, fallbacks_ = 0;
  std::vector<double> kkt_history_, step_history_;
};

}  // namespace idmpc
