// The real-time iteration of docs/newton.md ("Real-time iteration").

#include "idmpc/solvers/newton_mpc.hpp"

#include <algorithm>
#include <cmath>

#include "idmpc/error.hpp"
#include "idmpc/rbd/configuration.hpp"

namespace idmpc {

namespace {

const NewtonMpcSettings& checked(const NewtonMpcSettings& s) {
  if (!(s.sampling_period > 0.0) || !std::isfinite(s.sampling_period)) {
    idmpc::fail("NewtonMpc: sampling_period must be positive and finite, got ", s.sampling_period);
  }
  if (!(s.Tf > 0.0) || !std::isfinite(s.Tf)) idmpc::fail("NewtonMpc: Tf must be positive and finite, got ", s.Tf);
  if (!(s.alpha >= 0.0) || !std::isfinite(s.alpha)) {
    idmpc::fail("NewtonMpc: alpha must be finite and >= 0, got ", s.alpha);
  }
  if (!(s.min_horizon_ratio > 0.0 && s.min_horizon_ratio <= 1.0)) {
    idmpc::fail("NewtonMpc: min_horizon_ratio must be in (0, 1], got ", s.min_horizon_ratio);
  }
  if (s.iterations < 1) idmpc::fail("NewtonMpc: iterations must be at least 1, got ", s.iterations);
  if (!(s.divergence_threshold > 0.0)) {
    idmpc::fail("NewtonMpc: divergence_threshold must be positive, got ", s.divergence_threshold);
  }
  return s;
}

// out = a + theta (b - a) for vectors of one size.
void lerp(const VectorX& a, const VectorX& b, double theta, VectorX& out) {
  out = a + theta * (b - a);
}

// Position p on a grid of n + 1 points (clamped): the interval j (0 .. n - 1) and theta in
// [0, 1] with p = j + theta. For n = 0: j = 0, theta = 0.
void locate(double p, int n, int& j, double& theta) {
  if (n == 0) {
    j = 0;
    theta = 0.0;
    return;
  }
  p = std::clamp(p, 0.0, static_cast<double>(n));
  j = std::min(static_cast<int>(std::floor(p)), n - 1);
  theta = p - j;
}

}  // namespace

NewtonMpc::NewtonMpc(MultipleShootingProblem& problem, NewtonMpcSettings settings)
    : problem_(problem),
      settings_(checked(settings)),
      newton_(problem, settings.initialization),
      z_(problem.createIterate()),
      backup_(z_),
      shifted_(z_),
      multipliers_backup_(problem.N(), problem.nx(), problem.nw(), problem.m()),
      shifted_multipliers_(multipliers_backup_),
      tau_(VectorX::Zero(problem.model().nv)),
      q_app_(VectorX::Zero(problem.model().nq)),
      v_app_(VectorX::Zero(problem.model().nv)),
      dq_(VectorX::Zero(problem.model().nv)),
      step_(VectorX::Zero(problem.model().nv)) {}

double NewtonMpc::horizon(double t) const {
  const NewtonMpcSettings& s = settings_;
  const double T = s.alpha == 0.0 ? s.Tf : s.Tf * (1.0 - std::exp(-s.alpha * t));
  return std::max(T, s.min_horizon_ratio * s.Tf);
}

SolverStatus NewtonMpc::initialize(double t0, const VectorX& x0, const ShootingIterate& z0) {
  checkVector(x0, dimX(), "NewtonMpc::initialize: x0");
  problem_.checkIterate(z0);
  z_ = z0;
  for (VectorX& l : newton_.multipliers().lambda) l.setZero();
  for (VectorX& m : newton_.multipliers().mu) m.setZero();
  const SolverStatus s = newton_.solve(t0, x0, horizon(t0), z_);
  residual_norm_ = newton_.kktResidual();
  t_ = t0;
  initialized_ = true;
  return s;
}

SolverStatus NewtonMpc::initialize(double t0, const VectorX& x0) {
  checkVector(x0, dimX(), "NewtonMpc::initialize: x0");
  problem_.iterateAtState(x0, shifted_);
  return initialize(t0, x0, shifted_);
}

// The solution of the knot times t_ + i T(t_) / N moved to the knot times t + i T(t) / N: per
// knot the states interpolated between the two old knots around its time (on the manifold
// for q), per stage a_i, f_i and mu_i likewise between the old stages, lambda as the states;
// beyond the old horizon the last knot or stage is held.
void NewtonMpc::shift(double t) {
  const Model& model = problem_.model();
  const int N = problem_.N();
  const double dtau_old = horizon(t_) / N, dtau = horizon(t) / N;
  LqSolution& y = newton_.multipliers();
  int j = 0;
  double theta = 0.0;
  for (int i = 0; i <= N; ++i) {
    locate((t + i * dtau - t_) / dtau_old, N, j, theta);
    difference(model, z_.q[j], z_.q[j + 1], dq_);
    step_ = theta * dq_;
    integrate(model, z_.q[j], step_, shifted_.q[i]);
    lerp(z_.v[j], z_.v[j + 1], theta, shifted_.v[i]);
    lerp(y.lambda[j], y.lambda[j + 1], theta, shifted_multipliers_.lambda[i]);
  }
  for (int i = 0; i < N; ++i) {
    locate((t + i * dtau - t_) / dtau_old, N - 1, j, theta);
    const int k = std::min(j + 1, N - 1);
    lerp(z_.a[j], z_.a[k], theta, shifted_.a[i]);
    lerp(z_.f[j], z_.f[k], theta, shifted_.f[i]);
    lerp(y.mu[j], y.mu[k], theta, shifted_multipliers_.mu[i]);
  }
  std::swap(z_, shifted_);
  std::swap(y.lambda, shifted_multipliers_.lambda);
  std::swap(y.mu, shifted_multipliers_.mu);
}

SolverStatus NewtonMpc::fail(SolverStatus s) {
  z_ = backup_;
  newton_.multipliers() = multipliers_backup_;
  return s;
}

SolverStatus NewtonMpc::update(double t, const VectorX& x) {
  if (!initialized_) return SolverStatus::NotInitialized;
  if (x.size() != dimX() || !x.allFinite() || !std::isfinite(t)) return SolverStatus::NonFinite;
  backup_ = z_;
  multipliers_backup_ = newton_.multipliers();
  shift(t);
  t_ = t;
  const SolverStatus s = newton_.iterate(t, x, horizon(t), z_, settings_.iterations,
                                         settings_.line_search, settings_.hessian);
  residual_norm_ = newton_.kktHistory().empty() ? 0.0 : newton_.kktHistory().front();
  if (s == SolverStatus::NonFinite || !std::isfinite(residual_norm_)) return fail(SolverStatus::NonFinite);
  if (residual_norm_ > settings_.divergence_threshold) return fail(SolverStatus::Diverged);
  if (s != SolverStatus::Ok) return fail(s);
  for (size_t i = 0; i < z_.q.size(); ++i) {
    if (!z_.q[i].allFinite() || !z_.v[i].allFinite()) return fail(SolverStatus::NonFinite);
    if (i < z_.a.size() && (!z_.a[i].allFinite() || !z_.f[i].allFinite())) return fail(SolverStatus::NonFinite);
  }
  return SolverStatus::Ok;
}

const VectorX& NewtonMpc::solutionU() {
  problem_.toU(z_, newton_.multipliers(), horizon(t_), U_);
  return U_;
}

const VectorX& NewtonMpc::appliedTorque(const VectorX& x, double delay) {
  const Model& model = problem_.model();
  const int nq = model.nq, nv = model.nv;
  // Eq. (34): q (+) delay v, v + delay a_0.
  if (delay > 0.0) {
    step_ = delay * x.tail(nv);
    integrate(model, x.head(nq), step_, q_app_);
    v_app_ = x.tail(nv) + delay * z_.a[0];
  } else {
    q_app_ = x.head(nq);
    v_app_ = x.tail(nv);
  }
  tau_ = problem_.torque(q_app_, v_app_, z_);
  for (int k : model.passive_dofs) tau_[k] = 0.0;
  return tau_;
}

}  // namespace idmpc
