// `idmpc walk`: ANYmal walking in MuJoCo under a velocity command (docs/walking.md).

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "options.hpp"
#ifdef IDMPC_HAVE_MUJOCO
#include "idmpc/experiments/walk_experiment.hpp"
#endif
#include "idmpc/error.hpp"
#include "output.hpp"

namespace idmpc::apps {

namespace {
constexpr const char* kWalkHelp = "ANYmal walking under a velocity command, simulated in MuJoCo";
}  // namespace

#ifndef IDMPC_HAVE_MUJOCO
void addWalkCommand(CLI::App& app) {
  addMujocoOnlyCommand(app, "walk", kWalkHelp);
}
#else
using namespace idmpc::experiments;

namespace {

// A margin with its unit; one that was never recorded (+inf) reads "none".
std::string margin(double x, const char* unit) {
  if (std::isinf(x) && x > 0.0) return "none";
  std::ostringstream os;
  os << std::setprecision(4) << x << " " << unit;
  return os.str();
}

void printSummary(const WalkSettings& s, const WalkSummary& r) {
  std::cout << std::setprecision(4) << "\nANYmal walking (" << gaitKindName(s.gait) << "), "
            << s.duration << " s:\n"
            << "  success " << (r.success ? "yes" : "no") << " (" << r.status << ")\n"
            << "  commanded vx " << r.cmd_vx << " m/s, vy " << r.cmd_vy << " m/s, yaw rate "
            << r.cmd_yaw_rate << " rad/s\n"
            << "  achieved  vx " << r.mean_vx << " m/s, vy " << r.mean_vy << " m/s, yaw rate "
            << r.mean_yaw_rate << " rad/s (means over the last half)\n"
            << "  errors    vx " << r.vx_error << " m/s, vy " << r.vy_error << " m/s, yaw rate "
            << r.yaw_rate_error << " rad/s (each may reach max(" << 100.0 * s.velocity_tol
            << " % of its command, " << s.velocity_floor << " m/s or " << s.yaw_rate_floor
            << " rad/s))\n"
            << "  lateral drift " << r.lateral_drift_m << " m, distance " << r.distance_m
            << " m, min base height " << r.min_base_height_m << " m"
            << (r.base_contact ? ", the base touched the floor" : "") << "\n"
            << "  max stance slip " << r.max_slip_m << " m (of " << r.slips.size()
            << " recorded stance phases), min cone margin "
            << margin(r.min_plan_contact_margin, "N") << ", min torque margin "
            << margin(r.min_plan_torque_margin, "N m") << "\n"
            << "  max |tau| commanded " << r.max_commanded_torque_nm << " N m, applied "
            << r.max_applied_torque_nm << " N m (saturated at the effort limits)\n"
            << "  update: mean " << r.mean_update_ms << " ms, median " << r.median_update_ms
            << ", p99 " << r.p99_update_ms << ", max " << r.max_update_ms << " (period "
            << 1e3 * s.sampling_period << " ms), " << r.updates << " updates, " << r.failures
            << " failed\n";
}

}  // namespace

void addWalkCommand(CLI::App& app) {
  struct Options {
    std::string out = "out/walk";
    std::string gait = "trot";
    std::string solver = "newton";
    bool no_plot = false, no_inequalities = false, video = false;
    WalkSettings s;
  };
  auto o = std::make_shared<Options>();
  WalkSettings& s = o->s;
  CLI::App* cmd = app.add_subcommand("walk", kWalkHelp);
  auto t = std::make_shared<OptionTable>(cmd, "walk");
  t->add("--gait", "gait", o->gait, "trot, crawl, pace or stand");
  t->add("--vx", "vx", s.vx, "commanded forward velocity (heading frame) [m/s]");
  t->add("--vy", "vy", s.vy, "commanded lateral velocity (heading frame) [m/s]");
  t->add("--yaw-rate", "yaw_rate", s.yaw_rate, "commanded yaw rate [rad/s]");
  t->add("--duration", "duration", s.duration, "simulated time [s]");
  t->add("--stand-time", "stand_time", s.stand_time,
         "standing on four feet before the gait starts (the command then ramps in over 1 s) [s]");
  t->add("--out", "out", o->out, "output directory");
  t->add("--solver", "solver", o->solver, "newton (the only solver of the walk)");
  t->add("--newton-iterations", "newton_iterations", s.newton_iterations,
         "Newton iterations per update");
  t->add("--N", "N", s.N, "horizon stages");
  t->add("--T", "T", s.T, "horizon length [s]");
  t->add("--dt", "sampling_period", s.sampling_period, "sampling period [s]");
  t->add("--sim-dt", "sim_timestep", s.sim_timestep, "MuJoCo time step [s]");
  t->add("--period", "period", s.period, "gait period [s] (0: the gait's own)");
  t->add("--duty", "duty", s.duty, "duty factor, the stance fraction of a cycle (0: the gait's own)");
  t->add("--swing-height", "swing_height", s.swing_height, "apex of the swing curve [m]");
  t->add("--raibert-gain", "raibert_gain", s.raibert_gain,
         "foothold += gain (v_measured - v_command) [s]");
  t->add("--swing-weight", "swing_weight", s.swing_weight, "weight of the swing feet's tracking");
  t->add("--terminal-weight", "terminal_weight", s.terminal_weight, "terminal cost weight");
  t->add("--base-height", "base_height", s.base_height, "reference base height [m]");
  t->add("--kv", "k_v", s.k_v, "Baumgarte velocity gain");
  t->add("--kq", "k_q", s.k_q, "Baumgarte position gain");
  t->add("--mu", "friction_mu", s.friction_mu, "friction coefficient of the cones");
  t->add("--threads", "threads", s.threads, "threads for the stage evaluations (0: all cores)");
  t->add("--push", "push", s.push_force, "lateral (world y) push on the base [N]");
  t->add("--push-time", "push_time", s.push_time, "start of the push [s]");
  t->add("--push-duration", "push_duration", s.push_duration, "length of the push [s]");
  t->add("--height-gain", "height_integral_gain", s.height_integral_gain,
         "integral action on the base height [N/(m s)] (0: off)");
  t->add("--min-height", "min_height", s.min_height, "success: the base stays above this [m]");
  t->add("--velocity-tol", "velocity_tol", s.velocity_tol,
         "success: relative error of the mean velocity and yaw rate");
  t->add("--velocity-floor", "velocity_floor", s.velocity_floor,
         "success: the mean velocities' error may always reach this [m/s]");
  t->add("--yaw-rate-floor", "yaw_rate_floor", s.yaw_rate_floor,
         "success: the mean yaw rate's error may always reach this [rad/s]");
  t->add("--drift-tol", "drift_tol", s.drift_tol, "success: largest lateral drift [m]");
  t->add("--slip-tol", "slip_tol", s.slip_tol, "success: largest stance-foot slip [m]");
  t->add("--cone-tol", "cone_tol", s.cone_tol,
         "success: how far a plan's force may leave its cone [N]");
  cmd->add_flag("--no-inequalities", o->no_inequalities,
                "without friction cones, unilateral normal forces and torque limits");
  cmd->add_flag("--no-plot", o->no_plot, "do not draw the figures");
  t->add("--video-fps", "video_fps", s.video.fps,
         "--video: target frame rate (a frame every round(1/(fps dt)) periods, played in real time)");
  cmd->add_flag("--video", o->video, "write OUT/video.mp4 (MuJoCo offscreen rendering, encoded by ffmpeg)");
  cmd->callback([o, t] {
    t->applyConfig();
    WalkSettings& s = o->s;
    s.gait = parseGaitKind(o->gait);
    s.solver = parseSolverKind(o->solver);
    s.inequalities = !o->no_inequalities;
    if (o->video) s.video.path = o->out + "/video.mp4";
    validate(s);  // before anything is written
    const OutputFolder folder(o->out);
    std::cerr << "walk (" << gaitKindName(s.gait) << ", " << solverKindName(s.solver) << "): vx "
              << s.vx << " m/s, vy " << s.vy << " m/s, yaw rate " << s.yaw_rate << " rad/s, "
              << s.duration << " s of simulated time at " << 1.0 / s.sampling_period
              << " Hz, writing " << o->out << "\n";
    std::vector<WalkRow> log;
    const WalkSummary r = runWalk(s, &log, &std::cerr);
    writeWalk(o->out, s, r, log);
    // The forces figure draws each cone of this friction coefficient.
    std::ostringstream mu;
    mu << std::setprecision(17) << s.friction_mu;
    drawLogFigures(!o->no_plot, "plot_walk.py", o->out,
                   {"fig_velocity.png", "fig_feet.png", "fig_forces.png", "fig_timing.png"},
                   {mu.str()});
    // A video that failed during the run: the log and summary are written, the run is not ok.
    if (!r.video.error.empty()) fail(r.video.error);
    printSummary(s, r);
  });
}
#endif

}  // namespace idmpc::apps
