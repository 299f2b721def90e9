// The Newton-type solver of docs/newton.md ("Newton iteration", "Line search").

#include "idmpc/solvers/newton_solver.hpp"

#include <algorithm>
#include <cmath>

#include "idmpc/error.hpp"

namespace idmpc {

NewtonSolver::NewtonSolver(ShootingProblem& problem, NewtonSettings settings)
    : problem_(problem),
      settings_(settings),
      lq_(problem.createLqProblem()),
      step_(problem.N(), problem.nx(), problem.nw(), problem.m()),
      multipliers_(problem.N(), problem.nx(), problem.nw(), problem.m()),
      riccati_(problem.N(), problem.nx(), problem.nw(), problem.m()),
      trial_(problem.createIterate()),
      rx_(VectorX::Zero(problem.nx())),
      rw_(VectorX::Zero(problem.nw())) {
  const NewtonSettings& s = settings_;
  if (s.max_iterations < 1) fail("NewtonSolver: max_iterations must be at least 1, got ", s.max_iterations);
  if (!(s.kkt_tolerance > 0.0) || !std::isfinite(s.kkt_tolerance)) {
    fail("NewtonSolver: kkt_tolerance must be positive and finite, got ", s.kkt_tolerance);
  }
  if (!(s.armijo > 0.0 && s.armijo < 0.5)) fail("NewtonSolver: armijo must be in (0, 0.5), got ", s.armijo);
  if (!(s.backtracking > 0.0 && s.backtracking < 1.0)) {
    fail("NewtonSolver: backtracking must be in (0, 1), got ", s.backtracking);
  }
  if (!(s.min_step > 0.0 && s.min_step < 1.0)) fail("NewtonSolver: min_step must be in (0, 1), got ", s.min_step);
  if (!(s.penalty_margin > 1.0) || !std::isfinite(s.penalty_margin)) {
    fail("NewtonSolver: penalty_margin must be above 1 and finite, got ", s.penalty_margin);
  }
  if (!(s.regularization >= 0.0) || !std::isfinite(s.regularization)) {
    fail("NewtonSolver: regularization must be finite and non-negative, got ", s.regularization);
  }
  kkt_history_.reserve(static_cast<size_t>(s.max_iterations) + 2);
  step_history_.reserve(static_cast<size_t>(s.max_iterations) + 2);
}

double NewtonSolver::kktResidual(const LqProblem& lq, const LqSolution& y) {
  const int N = lq.N();
  double r = lq.dx0.lpNorm<Eigen::Infinity>();
  for (int i = 0; i < N; ++i) {
    const LqStage& s = lq.stages[static_cast<size_t>(i)];
    const VectorX& lambda_next = y.lambda[static_cast<size_t>(i + 1)];
    const VectorX& mu = y.mu[static_cast<size_t>(i)];
    // The gradient in x_0 holds lambda_0, the free multiplier of x_0 = x: no condition.
    if (i > 0) {
      rx_ = s.qx - y.lambda[static_cast<size_t>(i)];
      rx_.noalias() += s.A.transpose() * lambda_next;
      rx_.noalias() += s.Dx.transpose() * mu;
      r = std::max(r, rx_.lpNorm<Eigen::Infinity>());
    }
    rw_ = s.qw;
    rw_.noalias() += s.B.transpose() * lambda_next;
    rw_.noalias() += s.Dw.transpose() * mu;
    r = std::max(r, rw_.lpNorm<Eigen::Infinity>());
    r = std::max(r, s.b.lpNorm<Eigen::Infinity>());
    r = std::max(r, s.d.lpNorm<Eigen::Infinity>());
  }
  rx_ = lq.qN - y.lambda[static_cast<size_t>(N)];
  return std::max(r, rx_.lpNorm<Eigen::Infinity>());
}

// The multipliers move with the primal step: y += alpha (y_QP - y).
void NewtonSolver::updateMultipliers(double alpha) {
  for (size_t i = 0; i < multipliers_.lambda.size(); ++i) {
    multipliers_.lambda[i] += alpha * (step_.lambda[i] - multipliers_.lambda[i]);
  }
  for (size_t i = 0; i < multipliers_.mu.size(); ++i) {
    multipliers_.mu[i] += alpha * (step_.mu[i] - multipliers_.mu[i]);
  }
}

// Backtracking on phi = J + rho ||c||_1 from alpha = 1. The step solves the linearised
// equalities, so phi's directional derivative is grad J^T dz - rho ||c||_1. Returns the
// accepted alpha (z updated), or 0.
double NewtonSolver::lineSearch(double t, const VectorX& x, double horizon,
                                ShootingIterate& z) {
  double ymax = 0.0;
  for (const VectorX& l : step_.lambda) ymax = std::max(ymax, l.lpNorm<Eigen::Infinity>());
  for (const VectorX& m : step_.mu) ymax = std::max(ymax, m.lpNorm<Eigen::Infinity>());
  rho_ = std::max(rho_, settings_.penalty_margin * ymax);
  const ShootingProblem::Evaluation e0 = problem_.evaluate(t, x, horizon, z);
  const double phi0 = e0.cost + rho_ * e0.violation;
  double slope = lq_.qN.dot(step_.dx.back());
  for (int i = 0; i < lq_.N(); ++i) {
    const LqStage& s = lq_.stages[static_cast<size_t>(i)];
    slope += s.qx.dot(step_.dx[static_cast<size_t>(i)]) + s.qw.dot(step_.dw[static_cast<size_t>(i)]);
  }
  slope -= rho_ * e0.violation;
  // Near the solution the decrease the step promises drowns in the merit function's rounding
  // error (rho times the roundoff of every equality: about 1e-10 relative for ANYmal's
  // forces): take the full step, which converges there.
  if (std::abs(slope) < 1e-10 * (1.0 + std::abs(phi0))) {
    problem_.retract(z, step_, 1.0, z);
    return 1.0;
  }
  for (double alpha = 1.0; alpha >= settings_.min_step; alpha *= settings_.backtracking) {
    problem_.retract(z, step_, alpha, trial_);
    const ShootingProblem::Evaluation e = problem_.evaluate(t, x, horizon, trial_);
    const double phi = e.cost + rho_ * e.violation;
    if (std::isfinite(phi) && phi <= phi0 + settings_.armijo * alpha * std::min(slope, 0.0)) {
      std::swap(z, trial_);
      return alpha;
    }
  }
  return 0.0;
}

// The Newton step from the linearisation in lq_ (Gauss-Newton Hessians), with the Hessians
// of `hessian` where they give a step.
bool NewtonSolver::step(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                        HessianMode hessian) {
  auto regularize = [&] {
    if (settings_.regularization > 0.0) {
      for (LqStage& s : lq_.stages) s.Qww.diagonal().array() += settings_.regularization;
    }
  };
  if (hessian != HessianMode::GaussNewton) {
    gauss_newton_ = lq_;
    problem_.linearize(t, x, horizon, z, lq_, hessian, multipliers_);
    regularize();
    if (riccati_.solve(lq_, step_)) return true;
    ++fallbacks_;
    lq_ = gauss_newton_;
  }
  regularize();
  return riccati_.solve(lq_, step_);
}

// One iteration: the linearisation at z, its KKT residual (into kkt and the history), the
// step, and its length by the line search or 1. Ok when z moved.
SolverStatus NewtonSolver::iteration(double t, const VectorX& x, double horizon, ShootingIterate& z,
                                     bool line_search, HessianMode hessian, double& kkt) {
  const double cost = problem_.linearize(t, x, horizon, z, lq_);
  kkt = kktResidual(lq_, multipliers_);  // first derivatives only
  kkt_history_.push_back(kkt);
  if (!std::isfinite(cost) || !std::isfinite(kkt)) return SolverStatus::NonFinite;
  if (kkt < settings_.kkt_tolerance) return SolverStatus::Ok;
  if (!step(t, x, horizon, z, hessian)) return SolverStatus::NotConverged;
  double alpha = 1.0;
  if (line_search) {
    alpha = lineSearch(t, x, horizon, z);
  } else {
    problem_.retract(z, step_, 1.0, z);
  }
  step_history_.push_back(alpha);
  if (alpha == 0.0) return SolverStatus::NotConverged;
  updateMultipliers(alpha);
  ++iterations_;
  return SolverStatus::Ok;
}

SolverStatus NewtonSolver::solve(double t, const VectorX& x, double horizon, ShootingIterate& z) {
  kkt_history_.clear();
  step_history_.clear();
  iterations_ = fallbacks_ = 0;
  double kkt = 0.0;
  for (int k = 0; k < settings_.max_iterations; ++k) {
    const SolverStatus s = iteration(t, x, horizon, z, true, settings_.hessian, kkt);
    if (s != SolverStatus::Ok) return s;
    if (kkt < settings_.kkt_tolerance) return SolverStatus::Ok;
  }
  problem_.linearize(t, x, horizon, z, lq_);
  kkt_history_.push_back(kktResidual(lq_, multipliers_));
  return kkt_history_.back() < settings_.kkt_tolerance ? SolverStatus::Ok : SolverStatus::NotConverged;
}

SolverStatus NewtonSolver::iterate(double t, const VectorX& x, double horizon, ShootingIterate& z,
                                   int iterations, bool line_search, HessianMode hessian) {
  kkt_history_.clear();
  step_history_.clear();
  iterations_ = fallbacks_ = 0;
  double kkt = 0.0;
  for (int k = 0; k < iterations; ++k) {
    const SolverStatus s = iteration(t, x, horizon, z, line_search, hessian, kkt);
    if (s != SolverStatus::Ok) return s;
  }
  return SolverStatus::Ok;
}

}  // namespace idmpc
