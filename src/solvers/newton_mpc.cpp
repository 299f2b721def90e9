// The real-time iteration of docs/newton.md ("Real-time iteration").

#include "idmpc/solvers/newton_mpc.hpp"

#include <utility>
#include <cmath>

#include "idmpc/error.hpp"
#include "idmpc/rbd/configuration.hpp"

namespace idmpc {

namespace {

const NewtonMpcSettings& checked(const NewtonMpcSettings& s) {
  if (!(s.sampling_period > 0.0) || !std::isfinite(s.sampling_period)) {
    idmpc::fail("NewtonMpc: sampling_period must be positive and finite, got ", s.sampling_period);
  }
  s.horizon.check("NewtonMpc");
  if (!(s.horizon.floor > 0.0)) idmpc::fail("NewtonMpc: horizon.floor must be > 0, got ", s.horizon.floor);
  if (s.iterations < 1) idmpc::fail("NewtonMpc: iterations must be at least 1, got ", s.iterations);
  if (!(s.divergence_threshold > 0.0)) {
    idmpc::fail("NewtonMpc: divergence_threshold must be positive, got ", s.divergence_threshold);
  }
  return s;
}

// The initialisation solves the barrier problem of the updates (docs/inequalities.md,
// "Barrier schedule") unless its smallest barrier parameter is set.
NewtonSettings initializationSettings(NewtonSettings s) {
  if (s.barrier_min == 0.0) s.barrier_min = s.barrier;
  return s;
}

}  // namespace

NewtonMpc::NewtonMpc(ShootingProblem& problem, NewtonMpcSettings settings)
    : problem_(problem),
      settings_(checked(settings)),
      newton_(problem, initializationSettings(settings.initialization)),
      z_(problem.createIterate()),
      backup_(z_),
      shifted_(z_),
      multipliers_backup_(problem.N(), problem.nx(), problem.nw(), problem.m()),
      shifted_multipliers_(multipliers_backup_) {}

double NewtonMpc::horizon(double t) const { return settings_.horizon.at(t); }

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

SolverStatus NewtonMpc::initialize(double t0, const VectorX& x0, const VectorX& U0) {
  checkVector(x0, dimX(), "NewtonMpc::initialize: x0");
  if (U0.size() == 0) {
    problem_.iterateAtState(x0, shifted_);
  } else {
    problem_.iterateFromU(x0, horizon(t0), U0, shifted_);
  }
  return initialize(t0, x0, shifted_);
}

// The previous solution moved to the new knot times (ShootingProblem::shift).
void NewtonMpc::shift(double t) {
  problem_.shift(z_, newton_.multipliers(), t_, horizon(t_), t, horizon(t), shifted_, shifted_multipliers_);
  std::swap(z_, shifted_);
  std::swap(newton_.multipliers(), shifted_multipliers_);
  problem_.warmStartSchedule(z_);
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
  SolverStatus s = SolverStatus::Ok;
  try {
    shift(t);
    s = newton_.iterate(t, x, horizon(t), z_, settings_.iterations, settings_.line_search,
                        settings_.hessian);
  } catch (const Error&) {
    // An iterate the algorithms refuse (a diverged quaternion, say): this update failed, and the
    // solution goes back to the last good one, as for any other failure.
    return fail(SolverStatus::Diverged);
  } catch (...) {
    fail(SolverStatus::Diverged);  // out of memory: the solver stays usable, the error goes on
    throw;
  }
  residual_norm_ = newton_.kktHistory().empty() ? 0.0 : newton_.kktHistory().front();
  if (s == SolverStatus::NonFinite || !std::isfinite(residual_norm_)) return fail(SolverStatus::NonFinite);
  if (residual_norm_ > settings_.divergence_threshold) return fail(SolverStatus::Diverged);
  if (s != SolverStatus::Ok) return fail(s);
  if (!ShootingProblem::allFinite(z_)) return fail(SolverStatus::NonFinite);
  t_ = t;  // the solution's time: a failed update keeps the last good solution and its time
  return SolverStatus::Ok;
}

const VectorX& NewtonMpc::solutionU() {
  problem_.toU(z_, newton_.multipliers(), horizon(t_), U_);
  return U_;
}

const VectorX& NewtonMpc::appliedTorque(const VectorX& x, double delay) {
  // The prediction extrapolates the plan; past its horizon it has no meaning.
  if (!(delay >= 0.0 && delay <= settings_.horizon.Tf)) {
    idmpc::fail("NewtonMpc::appliedTorque: the delay must be in [0, Tf = ", settings_.horizon.Tf, "] s, got ", delay);
  }
  return problem_.appliedTorque(x, delay, z_);
}

}  // namespace idmpc
