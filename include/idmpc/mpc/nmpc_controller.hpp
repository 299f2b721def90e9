#pragma once

// The NMPC controller: measured (q, v) at time t in, one update of its MpcSolver (C/GMRES,
// the Newton real-time iteration, or any other), torque out. It never
// throws inside the control loop, never outputs NaN and never a torque beyond its bound: on a
// non-finite measurement, a lost solution or a planned torque past the bound it returns a
// status and the safe torque.

#include <chrono>
#include <memory>

#include "idmpc/rbd/model.hpp"
#include "idmpc/solvers/mpc_solver.hpp"

namespace idmpc {

enum class ControlStatus {
  Ok,                  // solution updated, torque from it
  NotInitialized,      // initialize() was not called: safe torque
  NonFiniteInput,      // q, v or t not finite (or wrong size, or a free-flyer quaternion whose
                       // norm is off 1 by more than 0.1): safe torque, solution kept
  SolverFailure,       // the solver lost the solution (non-finite or diverged): safe torque
  TorqueLimit,         // the planned torque exceeds the bound on some dof: safe torque
};

const char* controlStatusName(ControlStatus s);

struct ControlOutput {
  const VectorX* torque = nullptr;  // nv, valid until the next update
  ControlStatus status = ControlStatus::NotInitialized;
  SolverStatus solver_status = SolverStatus::NotInitialized;
  double update_ms = 0.0;       // wall time of the update, including the torque (eq. 33)
  /// The solver's residual at the start of the update (MpcSolver::residualNorm): for
  /// C/GMRES ||F(U, x, t)|| with U the solution it started from (the last update's) and x
  /// the measured state; for Newton the KKT residual there (0 when no update ran;
  /// docs/experiments.md).
  double residual_norm = 0.0;
  int gmres_iterations = 0;  // the solver's inner iterations (GMRES or Newton)
};

struct NmpcSettings {
  /// Latency between the measurement and the application of the torque (eq. 34), s.
  double delay = 0.0;
  /// After a solver failure, keep outputting the safe torque until reset (true), or try to
  /// continue from the last finite solution (false).
  bool latch_failure = true;
  /// |tau_k| <= torque_limit_k for every dof (nv entries, +inf for none); past it the
  /// controller outputs the safe torque with status TorqueLimit and keeps solving (the plan
  /// may come back). Empty: the model's effort limits.
  VectorX torque_limit;
};

class NmpcController {
 public:
  /// A controller around `solver` (any MpcSolver: CGmresSolver, NewtonMpc, one of the user's),
  /// which must outlive it, for `model`'s state x = [q; v]. The torque is bounded by the
  /// model's effort limits unless settings gives a bound. Throws idmpc::Error for settings out
  /// of range or a solver whose state is not the model's. The safe torque defaults to zero.
  NmpcController(MpcSolver& solver, const Model& model, NmpcSettings settings = {});
  /// The solver's offline solve at (t0, [q0; v0]) from the guess U0 (MpcSolver::initialize;
  /// empty: the solver's own guess), and the failure latch cleared.
  SolverStatus initialize(double t0, const VectorX& q0, const VectorX& v0, const VectorX& U0 = VectorX());
  /// One control update. Never throws for run-time conditions.
  ControlOutput update(double t, const VectorX& q, const VectorX& v);
  void setSafeTorque(const VectorX& tau);
  const VectorX& safeTorque() const { return safe_torque_; }
  const VectorX& torqueLimit() const { return settings_.torque_limit; }
  const MpcSolver& solver() const { return *solver_; }
  MpcSolver& solver() { return *solver_; }
  bool failed() const { return failed_; }
  void reset() { failed_ = false; }

 private:
  void checkSettings();

  int nq_, nv_;
  NmpcSettings settings_;
  MpcSolver* solver_;
  VectorX x_, torque_, safe_torque_;
  bool failed_ = false;
};

}  // namespace idmpc
