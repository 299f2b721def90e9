#include "idmpc/solvers/cgmres_solver.hpp"

#include <cmath>
#include <string>

#include "idmpc/error.hpp"
#include "idmpc/util/memory.hpp"

namespace idmpc {

const char* solverStatusName(SolverStatus s) {
  return enumName(s, {"ok", "not initialized", "not converged", "non-finite", "diverged"});
}

namespace {

// The doubles of a Gmres(n, kmax): the basis V (n x (kmax + 1)), the Hessenberg matrix H
// ((kmax + 1) x kmax) and the vectors beside them.
double gmresDoubles(double n, double kmax) {
  return n * (kmax + 1) + (kmax + 1) * kmax + 5 * kmax + 2 * n + 2;
}

CGmresSettings checked(CGmresSettings s, int n) {
  if (!(s.sampling_period > 0.0)) fail("CGmresSettings: sampling_period must be > 0, got ", s.sampling_period);
  if (!(s.h > 0.0)) fail("CGmresSettings: h must be > 0, got ", s.h);
  if (s.zeta == 0.0) s.zeta = 1.0 / s.sampling_period;
  if (!(s.zeta > 0.0)) fail("CGmresSettings: zeta must be > 0, got ", s.zeta);
  if (s.kmax < 1) fail("CGmresSettings: kmax must be >= 1, got ", s.kmax);
  if (s.kmax > n) s.kmax = n;
  s.horizon.check("CGmresSettings");
  // NaN would switch the divergence check off (every comparison with it is false).
  if (!(s.divergence_threshold > 0.0)) {
    fail("CGmresSettings: divergence_threshold must be > 0 (inf for no check), got ", s.divergence_threshold);
  }
  if (s.newton_kmax <= 0 || s.newton_kmax > n) s.newton_kmax = n;
  // Refused before the members are allocated (docs/layers.md, "Threads"): the two Krylov
  // bases dominate, the initialisation's of n x (n + 1) unless newton_kmax is set, and the
  // solver's eleven vectors of n.
  const double bytes = 8.0 * (gmresDoubles(n, s.kmax) + gmresDoubles(n, s.newton_kmax) + 11.0 * n);
  checkMemory("CGmresSolver",
              "the Krylov bases of GMRES (kmax = " + std::to_string(s.kmax) +
                  ") and of the Newton-GMRES initialisation (newton_kmax = " +
                  std::to_string(s.newton_kmax) + ") for dimU = " + std::to_string(n) + " unknowns",
              bytes,
              "; use fewer stages N or a smaller newton_kmax");
  return s;
}
bool finite(const VectorX& x) { return x.allFinite(); }
}  // namespace

CGmresSolver::CGmresSolver(OcpProblem& ocp, CGmresSettings settings)
    : ocp_(ocp),
      settings_(checked(settings, ocp.dimU())),
      n_(ocp.dimU()),
      gmres_(n_, settings_.kmax, settings_.orthogonalization),
      newton_gmres_(n_, settings_.newton_kmax, settings_.orthogonalization),
      U_(VectorX::Zero(n_)),
      Udot_(VectorX::Zero(n_)),
      U_backup_(VectorX::Zero(n_)),
      F_(VectorX::Zero(n_)),
      Fxh_(VectorX::Zero(n_)),
      b_(VectorX::Zero(n_)),
      Utmp_(VectorX::Zero(n_)),
      xh_(VectorX::Zero(ocp.dimX())),
      Ftmp_(VectorX::Zero(n_)),
      dU_(VectorX::Zero(n_)),
      x_app_(VectorX::Zero(ocp.dimX())) {}

const VectorX& CGmresSolver::appliedTorque(const VectorX& x, double delay) {
  // The prediction (eq. 34) extrapolates the plan; past its horizon it has no meaning.
  if (!(delay >= 0.0 && delay <= settings_.horizon.Tf)) {
    fail("CGmresSolver::appliedTorque: the delay must be in [0, Tf = ", settings_.horizon.Tf, "] s, got ", delay);
  }
  if (delay > 0.0) {
    ocp_.predictState(x, U_, delay, x_app_);
    return ocp_.appliedTorque(x_app_, U_);
  }
  return ocp_.appliedTorque(x, U_);
}

double CGmresSolver::horizon(double t) const {
  return settings_.horizon.at(t);
}

void CGmresSolver::setSolution(const VectorX& U) {
  if (U.size() != n_) fail("CGmresSolver::setSolution: U has size ", U.size(), ", expected ", n_);
  U_ = U;
  Udot_.setZero();
  initialized_ = true;
}

SolverStatus CGmresSolver::initialize(double t0, const VectorX& x0, const VectorX& U0) {
  if (U0.size() != n_ && U0.size() != 0) {
    fail("CGmresSolver::initialize: U0 has size ", U0.size(), ", expected ", n_, " (or 0 for the current solution)");
  }
  if (x0.size() != ocp_.dimX()) {
    fail("CGmresSolver::initialize: x0 has size ", x0.size(), ", expected ", ocp_.dimX());
  }
  if (U0.size() != 0) U_ = U0;
  Udot_.setZero();
  const double T = horizon(t0);
  const double h = settings_.h;
  SolverStatus status = SolverStatus::NotConverged;
  for (int it = 0; it < settings_.newton_max_iterations; ++it) {
    ocp_.residual(t0, x0, T, U_, F_);
    residual_norm_ = F_.norm();
    if (!std::isfinite(residual_norm_)) return SolverStatus::NonFinite;
    if (residual_norm_ <= settings_.newton_tolerance) {
      status = SolverStatus::Ok;
      break;
    }
    // F_U dU = -F by GMRES with forward-difference products.
    b_ = -F_;
    dU_.setZero();
    double res = 0.0;
    newton_gmres_.solve(
        [&](const Eigen::Ref<const VectorX>& v, VectorX& out) {
          Utmp_ = U_ + h * v;
          ocp_.residual(t0, x0, T, Utmp_, Ftmp_);
          out = (Ftmp_ - F_) / h;
        },
        b_, dU_, res, 1e-3 * settings_.newton_tolerance);
    if (!finite(dU_)) return SolverStatus::NonFinite;
    U_ += dU_;
  }
  if (status != SolverStatus::Ok) {
    ocp_.residual(t0, x0, T, U_, F_);
    residual_norm_ = F_.norm();
    if (residual_norm_ <= settings_.newton_tolerance) status = SolverStatus::Ok;
  }
  initialized_ = true;
  return status;
}

SolverStatus CGmresSolver::update(double t, const VectorX& x) {
  if (!initialized_) return SolverStatus::NotInitialized;
  U_backup_ = U_;
  try {
    return advance(t, x);
  } catch (const Error&) {
    // An iterate the algorithms refuse (a diverged quaternion, say): this update failed; U is
    // the last good solution (advance changes it last) and GMRES restarts from Udot = 0.
    U_ = U_backup_;
    Udot_.setZero();
    return SolverStatus::Diverged;
  } catch (...) {
    U_ = U_backup_;
    Udot_.setZero();
    throw;
  }
}

SolverStatus CGmresSolver::advance(double t, const VectorX& x) {
  const double h = settings_.h;
  const double T = horizon(t);
  const double Th = horizon(t + h);
  // F(U, x, t) and F(U, x + h xdot, t + h); GMRES evaluates F(U + h Udot, x + h xdot, t + h)
  // itself, for its initial residual.
  ocp_.residual(t, x, T, U_, F_);
  residual_norm_ = F_.norm();
  ocp_.predictState(x, U_, h, xh_);
  ocp_.residual(t + h, xh_, Th, U_, Fxh_);
  // A failure leaves U as it was (the last good solution) and restarts GMRES from Udot = 0.
  if (!std::isfinite(residual_norm_) || !finite(Fxh_)) {
    Udot_.setZero();
    return SolverStatus::NonFinite;
  }
  if (residual_norm_ > settings_.divergence_threshold) {
    Udot_.setZero();
    return SolverStatus::Diverged;
  }
  // GMRES solves A Udot = b from Udot_prev with b = -zeta F - (Fxh - F) / h and
  // A v = (F(U + h v, xh, t + h) - Fxh) / h; its initial residual is b - A Udot_prev.
  b_ = -settings_.zeta * F_ - (Fxh_ - F_) / h;
  double res = 0.0;
  last_iterations_ = gmres_.solve(
      [&](const Eigen::Ref<const VectorX>& v, VectorX& out) {
        Utmp_ = U_ + h * v;
        ocp_.residual(t + h, xh_, Th, Utmp_, Ftmp_);
        out = (Ftmp_ - Fxh_) / h;
      },
      b_, Udot_, res);
  const double bnorm = b_.norm();
  last_gmres_relres_ = bnorm > 0.0 ? res / bnorm : 0.0;
  if (!std::isfinite(res) || !finite(Udot_)) {  // res is NaN when F(U + h Udot) was
    Udot_.setZero();
    return SolverStatus::NonFinite;
  }
  U_ += settings_.sampling_period * Udot_;
  if (!finite(U_)) {
    U_ = U_backup_;
    Udot_.setZero();
    return SolverStatus::NonFinite;
  }
  return SolverStatus::Ok;
}

}  // namespace idmpc
