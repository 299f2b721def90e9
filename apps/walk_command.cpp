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
    bool no_plot = false, no_inequalities = false, video = false;
    WalkSettings s;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("walk", kWalkHelp);
  auto t = std::make_shared<OptionTable>(cmd, "walk");
  t->addSettings(walkSettingsTable(), o->s);
  t->add("--out", "out", o->out, "output directory");
  cmd->add_flag("--no-inequalities", o->no_inequalities,
                "without friction cones, unilateral normal forces and torque limits");
  cmd->add_flag("--no-plot", o->no_plot, "do not draw the figures");
  cmd->add_flag("--video", o->video, "write OUT/video.mp4 (MuJoCo offscreen rendering, encoded by ffmpeg)");
  cmd->callback([o, t] {
    t->applyConfig();
    WalkSettings& s = o->s;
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
