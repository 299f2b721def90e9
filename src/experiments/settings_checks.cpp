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
#include "idmpc/experiments/settings_table.hpp"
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

}  // namespace checks

namespace detail {

void checkSettingValue(const char* experiment, const char* name, const char* flag, double x, const SettingRange& r) {
  const bool ok = std::isfinite(x) && (r.lo_open ? x > r.lo : x >= r.lo) && x <= r.hi;
  if (ok) return;
  fail(experiment, ": ", name, flag[0] != '\0' ? " (" : "", flag, flag[0] != '\0' ? ")" : "", " must be finite and in ",
       r.lo_open ? "(" : "[", r.lo, ", ", r.hi, "], got ", x);
}

}  // namespace detail


void validate(const SwingUpSettings& s) {
  const char* e = "swingup";
  checkSettings(e, swingUpSettingsTable(), s);
  checks::loop(e, s.duration, s.sampling_period);
  if (s.q0.size() != 4) fail("swingup: q0 must have 4 entries, got ", s.q0.size());
  if (s.torque_limit > 0.0 && s.solver == SolverKind::Ipopt) {
    fail("swingup: --torque-limit is for --solver cgmres or newton (the Ipopt baseline has no inequality terms)");
  }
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
  checkSettings(e, sweepSettingsTable(), s);
  checks::loop(e, s.duration, s.sampling_period, "the duration per cell (--duration)", "the sampling period (--dt)");
  if (s.joints.empty()) fail("sweep: no nJ values (--joints)");
  if (s.passive.empty()) fail("sweep: no nP values (--passive)");
  const int max_joints = *std::max_element(s.joints.begin(), s.joints.end());
  for (int np : s.passive) {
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
}

namespace {

/// What the ANYmal closed loops in MuJoCo (twist and walk) share, by the same names: the
/// loop, the plant's time step (at most 0.5 ms, docs/experiments.md, "Plant"), Baumgarte's
/// gains, the terminal weight, the solver's threads and iterations, the push, the friction
/// coefficient, the height integral and the video.
template <class Settings>
void anymalCrossChecks(const char* e, const Settings& s) {
  checks::loop(e, s.duration, s.sampling_period);
  if (s.sim_timestep > s.sampling_period) {
    fail(e, ": the MuJoCo time step ", s.sim_timestep, " s exceeds the sampling period ",
         s.sampling_period, " s");
  }
  validate(e, s.video);
}


}  // namespace

void validate(const TwistSettings& s) {
  const char* e = "twist";
  checkSettings(e, twistSettingsTable(), s);
  anymalCrossChecks(e, s);
  const MeasurementSettings& m = s.measurement;
  checks::range(e, "the angle noise (--noise Q,P,V: Q)", m.sigma_angle, 0.0, 1.0, false);
  checks::range(e, "the position noise (--noise Q,P,V: P)", m.sigma_position, 0.0, 1.0, false);
  checks::range(e, "the velocity noise (--noise Q,P,V: V)", m.sigma_velocity, 0.0, 100.0, false);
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
  checkSettings(e, walkSettingsTable(), s);
  // Newton only: each landing stage's touch-down constraint is a row of the Newton
  // linearisation, which C/GMRES's continuation does not have.
  if (s.solver != SolverKind::Newton) {
    fail("walk: the walk runs the Newton solver only (--solver newton): its touch-down "
         "constraint is a row of the Newton linearisation, got --solver ",
         solverKindName(s.solver));
  }
  anymalCrossChecks(e, s);
  if (s.period > 0.0 && s.period < s.sampling_period) {
    fail("walk: the gait period (--period) ", s.period, " s is shorter than the sampling period ",
         s.sampling_period, " s (0 takes the gait's own)");
  }
  if (s.min_height >= s.base_height) {
    fail("walk: the minimum base height (--min-height) ", s.min_height,
         " m must be below the base height ", s.base_height, " m");
  }
}

void noteLoweredThreads(int threads, std::ostream* out) {
  static std::atomic<bool> noted{false};
  const int cores = hardwareThreads();
  if (out == nullptr || threads <= cores || noted.exchange(true)) return;
  *out << "idmpc: note: --threads " << threads << " lowered to " << cores
       << ", the machine's cores\n";
}

}  // namespace idmpc::experiments
