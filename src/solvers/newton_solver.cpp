// The Newton-type solver of docs/newton.md ("Newton iteration", "Line search").

#include "idmpc/solvers/newton_solver.hpp"

#include <algorithm>
#include <cmath>

#include "idmpc/error.hpp"
#include "idmpc/util/memory.hpp"

namespace idmpc {

namespace {

// Refuses, before the members are allocated, a problem whose per-stage blocks the machine
// cannot hold (docs/layers.md, "Threads"): per stage the two LqProblems (the step's and the
// Gauss-Newton copy), the two LqSolutions, the Riccati recursion's cost-to-go and gains, the
// trial iterate and the interior point's steps.
const NewtonSettings& checkMemoryFor(const ShootingProblem& p, const NewtonSettings& settings) {
  const double nx = p.nx(), nw = p.nw(), m = p.m(), ni = p.ni();
  const double lq_stage = 2 * nx * nx + 2 * nx * nw + nw * nw + m * (nx + nw) + 2 * nx + nw + m;
  const double solution = 2 * nx + nw + m;
  const double riccati = nx * nx + nx + (nw + m) * (nx + 1);
  const double iterate = p.model().nq + nx + nw + 2 * ni;
  const double doubles = 2 * lq_stage + 2 * solution + riccati + iterate + 2 * ni;
  checkStageMemory(
      "NewtonSolver", "the LQ subproblems, Riccati gains and iterates", p.N(), 8.0 * doubles);
  return settings;
}

}  // namespace

NewtonSolver::NewtonSolver(ShootingProblem& problem, NewtonSettings settings)
    : problem_(problem),
      settings_(checkMemoryFor(problem, settings)),
      lq_(problem.createLqProblem()),
      step_(problem.N(), problem.nx(), problem.nw(), problem.m()),
      multipliers_(problem.N(), problem.nx(), problem.nw(), problem.m()),
      riccati_(problem.N(), problem.nx(), problem.nw(), problem.m()),
      trial_(problem.createIterate()),
      rx_(VectorX::Zero(problem.nx())),
      rw_(VectorX::Zero(problem.nw())),
      ds_(static_cast<size_t>(problem.N()), VectorX::Zero(problem.ni())),
      ddual_(ds_),
      dy_(VectorX::Zero(problem.nx() + problem.nw())),
      cy_(dy_),
      ci_(VectorX::Zero(problem.ni())) {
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
  if (!(s.barrier > 0.0) || !std::isfinite(s.barrier)) fail("NewtonSolver: barrier must be positive and finite, got ", s.barrier);
  if (!(s.barrier_min >= 0.0) || !std::isfinite(s.barrier_min)) {
    fail("NewtonSolver: barrier_min must be finite and non-negative, got ", s.barrier_min);
  }
  if (!(s.barrier_decrease > 0.0 && s.barrier_decrease < 1.0)) {
    fail("NewtonSolver: barrier_decrease must be in (0, 1), got ", s.barrier_decrease);
  }
  if (!(s.barrier_superlinear >= 1.0 && s.barrier_superlinear < 2.0)) {
    fail("NewtonSolver: barrier_superlinear must be in [1, 2), got ", s.barrier_superlinear);
  }
  if (!(s.barrier_kappa > 0.0) || !std::isfinite(s.barrier_kappa)) {
    fail("NewtonSolver: barrier_kappa must be positive and finite, got ", s.barrier_kappa);
  }
  if (!(s.fraction_to_boundary > 0.0 && s.fraction_to_boundary < 1.0)) {
    fail("NewtonSolver: fraction_to_boundary must be in (0, 1), got ", s.fraction_to_boundary);
  }
  kkt_history_.reserve(static_cast<size_t>(4 * s.max_iterations) + 2);
  step_history_.reserve(static_cast<size_t>(s.max_iterations) + 2);
}

double NewtonSolver::kktResidual(const LqProblem& lq, const LqSolution& y) { return kktResidual(lq, y, nullptr, 0.0); }

// With z: the stage gradients hold the interior-point terms dtau G^T (Sigma (g - s) - mu / s)
// the linearisation condensed into them (docs/inequalities.md); the Lagrangian's gradient
// has -dtau G^T lambda with z's duals instead, as Ipopt measures it: near the solution
// Sigma (g - s) is a tiny gap times a huge ratio, which would blur the residual.
double NewtonSolver::kktResidual(const LqProblem& lq, const LqSolution& y, const ShootingIterate* z, double dtau) {
  const int N = lq.N(), nx = problem_.nx();
  const bool interior = z && problem_.ni() > 0;
  const double barrier = problem_.barrier();
  double r = lq.dx0.lpNorm<Eigen::Infinity>();
  for (int i = 0; i < N; ++i) {
    const LqStage& s = lq.stages[static_cast<size_t>(i)];
    const VectorX& lambda_next = y.lambda[static_cast<size_t>(i + 1)];
    const VectorX& mu = y.mu[static_cast<size_t>(i)];
    if (interior) {
      const size_t k = static_cast<size_t>(i);
      const VectorX& sl = z->slack[k];
      const VectorX& du = z->dual[k];
      ci_ = problem_.inequalityValues(i) - sl;
      ci_ = dtau * (du.cwiseQuotient(sl).cwiseProduct(ci_) - barrier * sl.cwiseInverse() + du);
      cy_.noalias() = problem_.inequalityJacobian(i).transpose() * ci_;
    }
    // The gradient in x_0 holds lambda_0, the free multiplier of x_0 = x: no condition.
    if (i > 0) {
      rx_ = s.qx - y.lambda[static_cast<size_t>(i)];
      rx_.noalias() += s.A.transpose() * lambda_next;
      rx_.noalias() += s.Dx.transpose() * mu;
      if (interior) rx_ -= cy_.head(nx);
      r = std::max(r, rx_.lpNorm<Eigen::Infinity>());
    }
    rw_ = s.qw;
    rw_.noalias() += s.B.transpose() * lambda_next;
    rw_.noalias() += s.Dw.transpose() * mu;
    if (interior) rw_ -= cy_.tail(problem_.nw());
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

double NewtonSolver::inequalityResidual(const ShootingIterate& z) const {
  const int ni = problem_.ni();
  if (ni == 0) return 0.0;
  const double mu = problem_.barrier();
  double r = 0.0;
  for (int i = 0; i < problem_.N(); ++i) {
    const size_t k = static_cast<size_t>(i);
    const VectorX& g = problem_.inequalityValues(i);
    for (int j = 0; j < ni; ++j) {
      r = std::max({r, std::abs(g[j] - z.slack[k][j]), std::abs(z.slack[k][j] * z.dual[k][j] - mu)});
    }
  }
  return r;
}

// The slacks' and duals' steps from the LQ step (docs/inequalities.md, "Condensing"): with
// sigma = lambda / s and the linearised g_i + G_i dy_i - s_i - ds_i = 0,
//   ds = G dy + g - s,   dlambda = mu / s - lambda - sigma ds,
// and the largest step lengths of the fraction-to-the-boundary rule: on the slacks, and on
// the values of the affine rows that are feasible, which move by alpha dg = alpha (ds - (g -
// s)) exactly (docs/inequalities.md, "Affine rows").
void NewtonSolver::interiorPointStep(const ShootingIterate& z) {
  alpha_primal_ = alpha_dual_ = 1.0;
  const int ni = problem_.ni();
  if (ni == 0) return;
  const double mu = problem_.barrier(), tau = settings_.fraction_to_boundary;
  const int nx = problem_.nx();
  const std::vector<char>& affine = problem_.affineInequalities();
  for (int i = 0; i < problem_.N(); ++i) {
    const size_t k = static_cast<size_t>(i);
    dy_.head(nx) = step_.dx[k];
    dy_.tail(problem_.nw()) = step_.dw[k];
    const VectorX& s = z.slack[k];
    const VectorX& lam = z.dual[k];
    VectorX& ds = ds_[k];
    VectorX& dl = ddual_[k];
    ds.noalias() = problem_.inequalityJacobian(i) * dy_;
    const VectorX& g = problem_.inequalityValues(i);
    ds += g - s;
    for (int r = 0; r < ni; ++r) {
      dl[r] = mu / s[r] - lam[r] - lam[r] / s[r] * ds[r];
      if (ds[r] < 0.0) alpha_primal_ = std::min(alpha_primal_, -tau * s[r] / ds[r]);
      const double dg = ds[r] - (g[r] - s[r]);
      if (affine[static_cast<size_t>(r)] && g[r] > 0.0 && dg < 0.0) {
        alpha_primal_ = std::min(alpha_primal_, -tau * g[r] / dg);
      }
      if (dl[r] < 0.0) alpha_dual_ = std::min(alpha_dual_, -tau * lam[r] / dl[r]);
    }
  }
}

// out's slacks = z's + alpha ds, its duals = z's + alpha_dual dlambda (out may be z).
void NewtonSolver::moveInequalities(const ShootingIterate& z, double alpha, ShootingIterate& out) const {
  if (problem_.ni() == 0) return;
  for (size_t k = 0; k < ds_.size(); ++k) {
    out.slack[k] = z.slack[k] + alpha * ds_[k];
    out.dual[k] = z.dual[k] + alpha_dual_ * ddual_[k];
  }
}

// Backtracking on phi = J + B + rho ||c||_1 from the fraction-to-the-boundary step length,
// B the barrier term and c every equality, g - s among them. The step solves the linearised
// equalities, so phi's directional derivative is grad J^T dz + grad B^T ds - rho ||c||_1;
// grad J^T dz is the LQ gradient's product less the interior-point terms condensed into it
// (docs/inequalities.md, "Merit function"). Returns the accepted alpha (z updated), or 0.
double NewtonSolver::lineSearch(double t, const VectorX& x, double horizon,
                                ShootingIterate& z) {
  double ymax = 0.0;
  for (const VectorX& l : step_.lambda) ymax = std::max(ymax, l.lpNorm<Eigen::Infinity>());
  for (const VectorX& m : step_.mu) ymax = std::max(ymax, m.lpNorm<Eigen::Infinity>());
  const int ni = problem_.ni();
  for (size_t k = 0; k < ddual_.size() && ni > 0; ++k) {
    ymax = std::max(ymax, (z.dual[k] + alpha_dual_ * ddual_[k]).lpNorm<Eigen::Infinity>());
  }
  rho_ = std::max(rho_, settings_.penalty_margin * ymax);
  const ShootingProblem::Evaluation e0 = problem_.evaluate(t, x, horizon, z);
  const double phi0 = merit(e0);
  double slope = lq_.qN.dot(step_.dx.back());
  for (int i = 0; i < lq_.N(); ++i) {
    const LqStage& s = lq_.stages[static_cast<size_t>(i)];
    slope += s.qx.dot(step_.dx[static_cast<size_t>(i)]) + s.qw.dot(step_.dw[static_cast<size_t>(i)]);
  }
  if (ni > 0) {
    const double mu = problem_.barrier(), dtau = horizon / problem_.N();
    for (int i = 0; i < problem_.N(); ++i) {
      const size_t k = static_cast<size_t>(i);
      const VectorX& g = problem_.inequalityValues(i);  // at z: evaluate() ran there
      const VectorX& s = z.slack[k];
      const VectorX& lam = z.dual[k];
      for (int r = 0; r < ni; ++r) {
        const double gap = g[r] - s[r], Gdy = ds_[k][r] - gap;
        slope -= dtau * ((lam[r] / s[r]) * gap - mu / s[r]) * Gdy;  // the condensed terms
        slope -= dtau * mu * ds_[k][r] / s[r];                     // the barrier's
      }
    }
  }
  slope -= rho_ * e0.violation;
  const double alpha_max = alpha_primal_;
  // Near the solution the decrease the step promises drowns in the merit function's rounding
  // error (rho times the roundoff of every equality: about 1e-10 relative for ANYmal's
  // forces): take the full step, which converges there.
  if (std::abs(slope) < 1e-10 * (1.0 + std::abs(phi0))) {
    problem_.retract(z, step_, alpha_max, z);
    moveInequalities(z, alpha_max, z);
    return alpha_max;
  }
  for (double alpha = alpha_max; alpha >= settings_.min_step; alpha *= settings_.backtracking) {
    problem_.retract(z, step_, alpha, trial_);
    moveInequalities(z, alpha, trial_);
    const ShootingProblem::Evaluation e = problem_.evaluate(t, x, horizon, trial_);
    const double phi = merit(e);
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
  SolverStatus s = measure(t, x, horizon, z, kkt);
  if (s != SolverStatus::Ok || kkt < settings_.kkt_tolerance) return s;
  return advance(t, x, horizon, z, line_search, hessian);
}

// The linearisation at z and its KKT residual (first derivatives only).
SolverStatus NewtonSolver::measure(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                                   double& kkt) {
  const double cost = problem_.linearize(t, x, horizon, z, lq_);
  kkt = std::max(kktResidual(lq_, multipliers_, &z, horizon / problem_.N()), inequalityResidual(z));
  kkt_history_.push_back(kkt);
  if (!std::isfinite(cost) || !std::isfinite(kkt)) return SolverStatus::NonFinite;
  return SolverStatus::Ok;
}

// The step from the linearisation in lq_, and its length by the line search or the largest
// the fraction-to-the-boundary rule allows (1 without inequalities).
SolverStatus NewtonSolver::advance(double t, const VectorX& x, double horizon, ShootingIterate& z,
                                   bool line_search, HessianMode hessian) {
  if (!step(t, x, horizon, z, hessian)) return SolverStatus::NotConverged;
  interiorPointStep(z);
  double alpha = alpha_primal_;
  if (line_search) {
    alpha = lineSearch(t, x, horizon, z);
  } else {
    problem_.retract(z, step_, alpha, z);
    moveInequalities(z, alpha, z);
  }
  step_history_.push_back(alpha);
  if (alpha == 0.0) return SolverStatus::NotConverged;
  updateMultipliers(alpha);
  ++iterations_;
  return SolverStatus::Ok;
}

// Without inequalities: Newton iterations until the KKT residual is below the tolerance.
// With them, the barrier parameter starts at settings.barrier and decreases by the monotone
// rule (docs/inequalities.md, "Barrier schedule") whenever the barrier problem is solved to
// barrier_kappa mu; converged when the residual is below the tolerance at the smallest.
SolverStatus NewtonSolver::solve(double t, const VectorX& x, double horizon, ShootingIterate& z) {
  kkt_history_.clear();
  step_history_.clear();
  iterations_ = fallbacks_ = 0;
  const bool interior = problem_.ni() > 0;
  const double mu_min = settings_.barrier_min > 0.0 ? settings_.barrier_min : 0.1 * settings_.kkt_tolerance;
  double mu = std::max(settings_.barrier, mu_min);
  if (interior) {
    problem_.setBarrier(mu);
    problem_.initializeInequalities(t, x, horizon, z);
  }
  double kkt = 0.0;
  for (int k = 0; k <= settings_.max_iterations; ++k) {
    SolverStatus s = measure(t, x, horizon, z, kkt);
    while (s == SolverStatus::Ok && interior && mu > mu_min && kkt < settings_.barrier_kappa * mu) {
      mu = std::max(mu_min, std::min(settings_.barrier_decrease * mu, std::pow(mu, settings_.barrier_superlinear)));
      problem_.setBarrier(mu);
      s = measure(t, x, horizon, z, kkt);
    }
    if (s != SolverStatus::Ok) return s;
    if (kkt < settings_.kkt_tolerance && (!interior || mu <= mu_min)) return SolverStatus::Ok;
    if (k == settings_.max_iterations) break;
    s = advance(t, x, horizon, z, true, settings_.hessian);
    if (s != SolverStatus::Ok) return s;
  }
  return SolverStatus::NotConverged;
}

SolverStatus NewtonSolver::iterate(double t, const VectorX& x, double horizon, ShootingIterate& z,
                                   int iterations, bool line_search, HessianMode hessian) {
  kkt_history_.clear();
  step_history_.clear();
  iterations_ = fallbacks_ = 0;
  if (problem_.ni() > 0) {
    problem_.setBarrier(settings_.barrier);
    problem_.initializeInequalities(t, x, horizon, z);
  }
  double kkt = 0.0;
  for (int k = 0; k < iterations; ++k) {
    const SolverStatus s = iteration(t, x, horizon, z, line_search, hessian, kkt);
    if (s != SolverStatus::Ok) return s;
  }
  return SolverStatus::Ok;
}

}  // namespace idmpc
