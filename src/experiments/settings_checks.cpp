#include "idmpc/experiments/settings_checks.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/experiments/sweep_experiment.hpp"
#include "idmpc/experiments/swingup_experiment.hpp"
#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/experiments/walk_experiment.hpp"
#include "idmpc/util/parallel_for.hpp"

namespace idmpc::experiments {

namespace checks {

void range(const char* experiment, const char* name, double x, double lo, double hi,
           bool lo_open) {
  const bool ok = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && x <= hi;
  if (!ok) {
    fail(experiment, ": ", name, " must be finite and in ", lo_open ? "(" : "[", lo, ", ", hi,
         "], got ", x);
  }
}

void count(const char* experiment, const char* name, long long x, long long lo, long long hi) {
  if (x < lo || x > hi) fail(experiment, ": ", name, " must be in [", lo, ", ", hi, "], got ", x);
}

void loop(const char* experiment, double duration, double sampling_period,
          const char* duration_name, const char* period_name) {
  range(experiment, period_name, sampling_period, 0.0, 1.0, true);
  range(experiment, duration_name, duration, 0.0, 1e6, true);
  // A run shorter than one period makes no control update, and its summary would describe
  // a controller that never ran (docs/experiments.md, "At least one update").
  if (duration < sampling_period) {
    fail(experiment, ": ", duration_name, " ", duration, " s is shorter than one control period: ",
         period_name, " is ", sampling_period, " s, so the run would make no control update");
  }
  const double periods = duration / sampling_period;
  if (periods > 1e7) {
    fail(experiment, ": ", duration, " s at a period of ", sampling_period, " s is ", periods,
         " control periods (at most 1e7)");
  }
}

void horizon(const char* experiment, int N, int kmax, double Tf, double alpha, double h) {
  count(experiment, "N", N, 1, 10000);
  count(experiment, "kmax", kmax, 1, 100000);
  range(experiment, "Tf", Tf, 0.0, 1e3, true);
  range(experiment, "alpha", alpha, 0.0, 1e6, true);
  range(experiment, "h (the forward-difference step)", h, 0.0, 1e-2, true);
}

/// The chain experiments' cost weights (38)-(40): finite and non-negative.
void weights(const char* experiment, double Qq, double Qv, double Qa, double R) {
  range(experiment, "Qq", Qq, 0.0, 1e12, false);
  range(experiment, "Qv", Qv, 0.0, 1e12, false);
  range(experiment, "Qa", Qa, 0.0, 1e12, false);
  range(experiment, "R", R, 0.0, 1e12, false);
}

}  // namespace checks

namespace {

// Any count >= 0: one above the cores is lowered where the team is built, with a note
// (noteLoweredThreads; docs/layers.md, "Threads").
void threadCount(const char* experiment, int threads) {
  if (threads < 0) {
    fail(experiment, ": threads (--threads; 0: all cores) must be >= 0, got ", threads);
  }
}

}  // namespace

void validate(const SwingUpSettings& s) {
  const char* e = "swingup";
  checks::loop(e, s.duration, s.sampling_period);
  checks::horizon(e, s.N, s.kmax, s.Tf, s.alpha, s.h);
  checks::range(e, "zeta", s.zeta, 0.0, 1e9, false);
  checks::weights(e, s.Qq, s.Qv, s.Qa, s.R);
  checks::range(e, "ipopt_tol", s.ipopt_tol, 0.0, 1e6, true);
  if (s.q0.size() != 4) fail("swingup: q0 must have 4 entries, got ", s.q0.size());
  for (double q : s.q0) checks::range(e, "an entry of q0", q, -1e3, 1e3, false);
  checks::count(e, "newton_iterations (per update)", s.newton_iterations, 1, 1000);
  threadCount(e, s.threads);
  checks::range(e, "the torque limit (--torque-limit)", s.torque_limit, 0.0, 1e4, false);
  if (s.torque_limit > 0.0 && s.solver == SolverKind::Ipopt) {
    fail("swingup: --torque-limit is for --solver cgmres or newton (the Ipopt baseline has no inequality terms)");
  }
  checks::range(e, "the relaxed barrier's weight (--barrier-weight)", s.barrier_weight, 0.0, 1e6, true);
  checks::range(e, "the relaxed barrier's delta (--barrier-delta)", s.barrier_delta, 0.0, 1e4, true);
  checks::range(e, "the tip link's mass scale (--mass-scale)", s.mass_scale, 0.0, 10.0, true);
  checks::range(e, "the push force (--push)", s.push_force, -1e4, 1e4, false);
  checks::range(e, "the push time (--push-time)", s.push_time, 0.0, 1e6, false);
  checks::range(e, "the push duration", s.push_duration, 0.0, 1e6, false);
  if (s.plant != "rbd" && s.plant != "mujoco") {
    fail("swingup: unknown plant '", s.plant, "' (use rbd or mujoco)");
  }
  validate(e, s.video);
#ifndef IDMPC_HAVE_MUJOCO
  if (s.plant == "mujoco") {
    fail("swingup: --plant mujoco needs MuJoCo, and this idmpc was built without it "
         "(install libmujoco-dev and libqhull-dev, then rebuild)");
  }
#endif
#ifndef IDMPC_HAVE_IPOPT
  if (s.solver == SolverKind::Ipopt) fail("swingup: --solver ipopt needs Ipopt, and this idmpc was built without it");
#endif
}

void validate(const SweepSettings& s) {
  const char* e = "sweep";
  // The sweep's period is fixed (no option): its name carries no flag.
  checks::loop(e, s.duration, s.sampling_period, "the duration per cell (--duration)",
               "the sampling period");
  checks::horizon(e, s.N, s.kmax, s.Tf, s.alpha, s.h);
  if (s.joints.empty()) fail("sweep: no nJ values (--joints)");
  if (s.passive.empty()) fail("sweep: no nP values (--passive)");
  int max_joints = 0;
  for (int nj : s.joints) {
    checks::count(e, "an nJ value (--joints)", nj, 1, 256);
    max_joints = std::max(max_joints, nj);
  }
  for (int np : s.passive) {
    checks::count(e, "an nP value (--passive)", np, 0, 255);
    if (np >= max_joints) {
      fail("sweep: nP = ", np, " passive joints leave no actuated joint in any of the chains "
           "(nJ at most ", max_joints, ")");
    }
  }
  // A sweep that runs no cell would write empty tables and succeed (docs/experiments.md,
  // "Which cells run").
  bool any = false;
  for (int nj : s.joints) {
    for (int np : s.passive) any = any || sweepRunsCell(nj, np);
  }
  if (!any) {
    const auto list = [](const std::vector<int>& values) {
      std::string text;
      for (int x : values) text += (text.empty() ? "" : ",") + std::to_string(x);
      return text;
    };
    fail("sweep: no cell to run: nJ <= 32 runs only the paper's cells (nJ = 4: nP 0, 2; nJ = 8: "
         "nP 0, 2, 4; nJ = 16: nP 0 to 6, even; nJ = 24 and 32: nP 0 to 8, even), nJ > 32 every "
         "nP < nJ, and no pair of --joints ", list(s.joints), " and --passive ", list(s.passive),
         " is one");
  }
  checks::weights(e, s.Qq, s.Qv, s.Qa, s.R);
}

namespace {

/// What the ANYmal closed loops in MuJoCo (twist and walk) share, by the same names: the
/// loop, the plant's time step (at most 0.5 ms, docs/experiments.md, "Plant"), Baumgarte's
/// gains, the terminal weight, the solver's threads and iterations, the push, the friction
/// coefficient, the height integral and the video.
template <class Settings>
void anymalLoop(const char* e, const Settings& s) {
  checks::loop(e, s.duration, s.sampling_period);
  checks::range(e, "k_v (--kv)", s.k_v, 0.0, 1e6, false);
  checks::range(e, "k_q (--kq)", s.k_q, 0.0, 1e9, false);
  checks::range(e, "the MuJoCo time step (--sim-dt)", s.sim_timestep, 0.0, 5e-4, true);
  if (s.sim_timestep > s.sampling_period) {
    fail(e, ": the MuJoCo time step ", s.sim_timestep, " s exceeds the sampling period ",
         s.sampling_period, " s");
  }
  checks::range(e, "the terminal weight (--terminal-weight)", s.terminal_weight, 0.0, 1e6, false);
  threadCount(e, s.threads);
  checks::count(e, "newton_iterations (per update)", s.newton_iterations, 1, 1000);
  checks::range(e, "the push force (--push)", s.push_force, -1e4, 1e4, false);
  checks::range(e, "the push time (--push-time)", s.push_time, 0.0, 1e6, false);
  checks::range(e, "the push duration (--push-duration)", s.push_duration, 0.0, 1e6, false);
  checks::range(e, "the friction coefficient (--mu)", s.friction_mu, 0.0, 10.0, true);
  checks::range(e, "the height integral gain (--height-gain)", s.height_integral_gain, 0.0, 1e6,
                false);
  checks::range(e, "the height integral limit", s.height_integral_limit, 0.0, 1e4, false);
  validate(e, s.video);
}

}  // namespace

void validate(const TwistSettings& s) {
  const char* e = "twist";
  anymalLoop(e, s);
  checks::horizon(e, s.N, s.kmax, s.Tf, s.alpha, s.h);
  checks::range(e, "the yaw amplitude", s.yaw_amplitude, -1.5, 1.5, false);
  checks::range(e, "the terminal ramp (--terminal-ramp)", s.terminal_ramp, 0.0, 1e3, false);
  const MeasurementSettings& m = s.measurement;
  checks::range(e, "the angle noise (--noise Q,P,V: Q)", m.sigma_angle, 0.0, 1.0, false);
  checks::range(e, "the position noise (--noise Q,P,V: P)", m.sigma_position, 0.0, 1.0, false);
  checks::range(e, "the velocity noise (--noise Q,P,V: V)", m.sigma_velocity, 0.0, 100.0, false);
  checks::count(e, "the measurement delay (--delay, control periods)", m.delay_periods, 0, 1000);
  checks::range(e, "the base mass scale (--mass-scale)", s.mass_scale, 0.0, 10.0, true);
  if (s.solver == SolverKind::Ipopt) {
    fail("twist: --solver ipopt is not available for the twist: the Ipopt baseline needs a configuration that is a "
         "vector space, and ANYmal has a free-flyer (use cgmres or newton)");
  }
  if (s.inequalities && s.solver != SolverKind::Newton) {
    fail("twist: --inequalities needs --solver newton (C/GMRES's relaxed barrier is not tuned for the twist; docs/inequalities.md)");
  }
}

void validate(const WalkSettings& s) {
  const char* e = "walk";
  // Newton only: each landing stage's touch-down constraint is a row of the Newton
  // linearisation, which C/GMRES's continuation does not have.
  if (s.solver != SolverKind::Newton) {
    fail("walk: the walk runs the Newton solver only (--solver newton): its touch-down "
         "constraint is a row of the Newton linearisation, got --solver ",
         solverKindName(s.solver));
  }
  anymalLoop(e, s);
  checks::count(e, "N (the horizon's stages, --N)", s.N, 1, 10000);
  checks::range(e, "the horizon T (--T)", s.T, 0.0, 1e3, true);
  checks::range(e, "the gait period (--period; 0: the gait's own)", s.period, 0.0, 100.0, false);
  if (s.period > 0.0 && s.period < s.sampling_period) {
    fail("walk: the gait period (--period) ", s.period, " s is shorter than the sampling period ",
         s.sampling_period, " s (0 takes the gait's own)");
  }
  checks::range(e, "the duty factor (--duty; 0: the gait's own)", s.duty, 0.0, 1.0, false);
  checks::range(e, "the forward velocity (--vx)", s.vx, -1.5, 1.5, false);
  checks::range(e, "the lateral velocity (--vy)", s.vy, -1.5, 1.5, false);
  checks::range(e, "the yaw rate (--yaw-rate)", s.yaw_rate, -2.0, 2.0, false);
  checks::range(e, "the standing time (--stand-time)", s.stand_time, 0.0, 1e6, false);
  checks::range(e, "the base height (--base-height)", s.base_height, 0.0, 2.0, true);
  checks::range(e, "the swing height (--swing-height)", s.swing_height, 0.0, 1.0, false);
  checks::range(e, "the Raibert gain (--raibert-gain)", s.raibert_gain, 0.0, 10.0, false);
  checks::range(e, "the swing weight (--swing-weight)", s.swing_weight, 0.0, 1e12, false);
  checks::range(e, "the minimum base height (--min-height)", s.min_height, 0.0, 2.0, true);
  if (s.min_height >= s.base_height) {
    fail("walk: the minimum base height (--min-height) ", s.min_height,
         " m must be below the base height ", s.base_height, " m");
  }
  checks::range(e, "the velocity tolerance (--velocity-tol)", s.velocity_tol, 0.0, 1e3, true);
  checks::range(e, "the velocity floor (--velocity-floor)", s.velocity_floor, 0.0, 10.0, true);
  checks::range(e, "the yaw rate floor (--yaw-rate-floor)", s.yaw_rate_floor, 0.0, 10.0, true);
  checks::range(e, "the lateral drift tolerance (--drift-tol)", s.drift_tol, 0.0, 1e3, true);
  checks::range(e, "the slip tolerance (--slip-tol)", s.slip_tol, 0.0, 1e3, true);
  checks::range(e, "the cone tolerance (--cone-tol)", s.cone_tol, 0.0, 1e6, true);
}

void noteLoweredThreads(int threads, std::ostream* out) {
  static std::atomic<bool> noted{false};
  const int cores = hardwareThreads();
  if (out == nullptr || threads <= cores || noted.exchange(true)) return;
  *out << "idmpc: note: --threads " << threads << " lowered to " << cores
       << ", the machine's cores\n";
}

}  // namespace idmpc::experiments
