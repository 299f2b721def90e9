#pragma once

// The closed loop every experiment runs: at each control period the controller gets the
// plant's state and returns a torque, the plant advances one period under it (zero-order
// hold), and the experiment observes the period. The runner keeps the statistics all
// experiments report the same way (update times and residuals of the periods whose update
// succeeded, failures and the time of the first).

#include <algorithm>
#include <string>
#include <vector>

#include "idmpc/experiments/statistics.hpp"
#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/sim/plant.hpp"
#include "idmpc/spatial/fwd.hpp"

namespace idmpc::experiments {

/// What the controller answered in one control period. status 0 is success.
struct ControlSample {
  const VectorX* torque = nullptr;  ///< nv, valid until the next period
  double update_ms = 0.0;
  /// ||F(U, x, t)|| at the start of the update: U the solution the update started from, x
  /// the state the controller got (ControlOutput::residual_norm; docs/experiments.md).
  double residual_norm_before_update = 0.0;
  int status = 0;
};

/// The sample of an NmpcController's update (its status as the integer).
inline ControlSample controlSample(const ControlOutput& out) {
  return {out.torque, out.update_ms, out.residual_norm, static_cast<int>(out.status)};
}

/// One period as the experiment observes it, after the plant has advanced: t is the time of
/// the measurement, q and v the measured state the controller got (copies), the plant holds
/// the state at t + dt.
struct LoopPeriod {
  int k = 0;
  double t = 0.0;
  const VectorX& q;
  const VectorX& v;
  const ControlSample& control;
};

struct LoopStats {
  int periods = 0;                   ///< periods run
  int failures = 0;                  ///< periods whose status was not 0
  double first_failure_t = -1.0;     ///< the time of the first, or -1
  std::vector<double> update_ms;     ///< of the periods that succeeded
  double residual_sum = 0.0;         ///< of residual_norm_before_update, same periods
  std::string plant_failure;         ///< the plant's failure() that stopped the loop, if any
  /// The largest |entry| of the plant's appliedTorque() over the steps: the torque after the
  /// plant's saturation, zero on dofs without an actuator (Plant::setEffortLimit).
  double max_applied_torque = 0.0;
  double meanResidual() const { return update_ms.empty() ? 0.0 : residual_sum / update_ms.size(); }
  /// "ok", "failure at t = ..." or "plant failure: ..." (for summaries).
  std::string status() const;
};

/// Runs `periods` control periods of length dt from the plant's current state, starting at
/// time t0. control(t, q, v) returns a ControlSample; observe(const LoopPeriod&, const Plant&)
/// returns false to stop the loop early (a diverged run).
template <class Control, class Observe>
LoopStats runClosedLoop(Plant& plant, double t0, double dt, int periods, Control&& control,
                        Observe&& observe) {
  LoopStats stats;
  stats.update_ms.reserve(static_cast<size_t>(periods));
  VectorX q = plant.q(), v = plant.v();
  for (int k = 0; k < periods; ++k) {
    const double t = t0 + k * dt;
    q = plant.q();
    v = plant.v();
    const ControlSample sample = control(t, q, v);
    ++stats.periods;
    if (sample.status != 0) {
      if (stats.failures++ == 0) stats.first_failure_t = t;
    } else {
      stats.update_ms.push_back(sample.update_ms);
      stats.residual_sum += sample.residual_norm_before_update;
    }
    plant.step(*sample.torque, dt);
    if (plant.appliedTorque().size() > 0) {
      stats.max_applied_torque = std::max(stats.max_applied_torque, plant.appliedTorque().cwiseAbs().maxCoeff());
    }
    if (!plant.failure().empty()) {
      // The plant's state is no longer the robot's motion: stop before observing it, and
      // say why.
      stats.plant_failure = plant.failure();
      if (stats.failures++ == 0) stats.first_failure_t = t;
      break;
    }
    if (!observe(LoopPeriod{k, t, q, v, sample}, static_cast<const Plant&>(plant))) break;
  }
  return stats;
}

/// Fills the fields every experiment's summary has from the loop's statistics: updates,
/// mean / median / p99 / max update time, mean ||F|| at the start of the update.
template <class Summary>
void setTimings(const LoopStats& loop, Summary& summary) {
  const TimingStats timing = timingStats(loop.update_ms);
  summary.updates = static_cast<int>(loop.update_ms.size());
  summary.mean_update_ms = timing.mean;
  summary.median_update_ms = timing.median;
  summary.p99_update_ms = timing.p99;
  summary.max_update_ms = timing.max;
  summary.mean_residual_norm_before_update = loop.meanResidual();
}

}  // namespace idmpc::experiments
