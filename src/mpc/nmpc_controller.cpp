#include "idmpc/mpc/nmpc_controller.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "idmpc/error.hpp"

namespace idmpc {

const char* controlStatusName(ControlStatus s) {
  return enumName(s, {"ok", "not initialized", "non-finite input", "solver failure", "torque beyond the limit"});
}

void NmpcController::checkSettings() {
  const int nq = nq_, nv = nv_;
  if (solver_->dimX() != nq + nv) {
    fail("NmpcController: the problem's state has size ", solver_->dimX(), ", but nq + nv = ", nq + nv);
  }
  const NmpcSettings& settings = settings_;
  if (!(settings.delay >= 0.0) || !std::isfinite(settings.delay)) {
    fail("NmpcController: delay must be finite and >= 0, got ", settings.delay);
  }
  // The solvers refuse a prediction past the longest horizon, Tf (update must not throw).
  const double longest = solver_->horizon(std::numeric_limits<double>::max());
  if (settings.delay > longest) {
    fail("NmpcController: delay ", settings.delay, " s is longer than the horizon, ", longest, " s");
  }
  if (settings_.torque_limit.size() == 0) {
    settings_.torque_limit = VectorX::Constant(nv, std::numeric_limits<double>::infinity());
  }
  if (settings_.torque_limit.size() != nv) {
    fail("NmpcController: torque_limit has ", settings_.torque_limit.size(), " entries, nv = ", nv);
  }
  for (int k = 0; k < nv; ++k) {
    if (!(settings_.torque_limit[k] > 0.0)) {
      fail("NmpcController: torque_limit[", k, "] must be > 0 (+inf for none), got ",
           settings_.torque_limit[k]);
    }
  }
}

namespace {
NmpcSettings withEffortLimits(const Model& model, NmpcSettings settings) {
  if (settings.torque_limit.size() == 0) settings.torque_limit = model.effort_limit;
  return settings;
}
}  // namespace

NmpcController::NmpcController(MpcSolver& solver, const Model& model, NmpcSettings settings)
    : nq_(model.nq),
      nv_(model.nv),
      settings_(withEffortLimits(model, std::move(settings))),
      solver_(&solver),
      x_(VectorX::Zero(model.nq + model.nv)),
      torque_(VectorX::Zero(model.nv)),
      safe_torque_(VectorX::Zero(model.nv)) {
  checkSettings();
}

void NmpcController::setSafeTorque(const VectorX& tau) {
  if (tau.size() != nv_) fail("NmpcController::setSafeTorque: need ", nv_, " entries, got ", tau.size());
  for (int k = 0; k < nv_; ++k) {
    if (!std::isfinite(tau[k])) fail("NmpcController::setSafeTorque: entry ", k, " is ", tau[k], ", not finite");
  }
  for (int k = 0; k < nv_; ++k) {
    if (std::abs(tau[k]) > settings_.torque_limit[k]) {
      fail("NmpcController::setSafeTorque: entry ", k, " = ", tau[k], " exceeds the torque limit ",
           settings_.torque_limit[k]);
    }
  }
  safe_torque_ = tau;
}

SolverStatus NmpcController::initialize(double t0, const VectorX& q0, const VectorX& v0,
                                        const VectorX& U0) {
  if (q0.size() != nq_ || v0.size() != nv_ || !q0.allFinite() || !v0.allFinite()) {
    fail("NmpcController::initialize: the initial state must have ", nq_, " + ", nv_,
         " finite entries");
  }
  x_ << q0, v0;
  failed_ = false;
  return solver_->initialize(t0, x_, U0);
}

ControlOutput NmpcController::update(double t, const VectorX& q, const VectorX& v) {
  const auto start = std::chrono::steady_clock::now();
  ControlOutput out;
  out.torque = &safe_torque_;
  auto finish = [&](ControlOutput& o) {
    o.update_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return o;
  };
  if (!solver_->initialized()) {
    out.status = ControlStatus::NotInitialized;
    return finish(out);
  }
  if (q.size() != nq_ || v.size() != nv_ || !std::isfinite(t) || !q.allFinite() ||
      !v.allFinite()) {
    out.status = ControlStatus::NonFiniteInput;
    return finish(out);
  }
  // A free-flyer's quaternion (nq = nv + 1: q[3:7]) far from unit, a zero one above all, is no
  // measurement the algorithms can read (they would throw, and update never throws).
  if (nq_ == nv_ + 1 && !(std::abs(q.segment<4>(3).norm() - 1.0) <= 0.1)) {
    out.status = ControlStatus::NonFiniteInput;
    return finish(out);
  }
  if (failed_ && settings_.latch_failure) {
    out.status = ControlStatus::SolverFailure;
    return finish(out);
  }
  x_ << q, v;
  // An idmpc::Error from inside a solver (an iterate the algorithms refuse, such as a diverged
  // quaternion) is a failure of this update, never an exception out of the control loop.
  SolverStatus s = SolverStatus::Ok;
  const VectorX* tau = nullptr;
  try {
    s = solver_->update(t, x_);
    // The torque at the application time (eq. 34 when a delay is set, then eq. 33).
    if (s == SolverStatus::Ok) tau = &solver_->appliedTorque(x_, settings_.delay);
  } catch (const std::exception&) {
    // The solvers turn their own idmpc::Errors into statuses; what still arrives here (out of
    // memory, a solver of the user's) fails this update too.
    s = SolverStatus::Diverged;
  }
  out.solver_status = s;
  out.residual_norm = solver_->residualNorm();
  out.gmres_iterations = solver_->lastIterations();
  if (s != SolverStatus::Ok || !tau->allFinite()) {
    failed_ = true;
    out.status = ControlStatus::SolverFailure;
    return finish(out);
  }
  // The bound: |tau| > limit (NaN-safe: a comparison with NaN is false, and tau is finite).
  if (((tau->array().abs() - settings_.torque_limit.array()) > 0.0).any()) {
    out.status = ControlStatus::TorqueLimit;
    return finish(out);
  }
  torque_ = *tau;
  out.torque = &torque_;
  out.status = ControlStatus::Ok;
  return finish(out);
}

}  // namespace idmpc
