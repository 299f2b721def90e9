// `idmpc twist`: the paper's third experiment, ANYmal twisting on four feet in MuJoCo.

#include <iomanip>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "options.hpp"
#ifdef IDMPC_HAVE_MUJOCO
#include "idmpc/experiments/settings_checks.hpp"
#include "idmpc/experiments/twist_experiment.hpp"
#endif
#include "idmpc/error.hpp"
#include "output.hpp"

namespace idmpc::apps {

#ifndef IDMPC_HAVE_MUJOCO
void addTwistCommand(CLI::App& app) {
  addMujocoOnlyCommand(
      app, "twist", "Whole-body twisting of ANYmal on four feet, simulated in MuJoCo (paper 4.3)");
}
#else
using namespace idmpc::experiments;

namespace {

// "Q,P,V" (three numbers) into the noise of `m`; the ranges are checked by validate().
void parseNoise(const std::string& text, MeasurementSettings& m) {
  double x[3];
  std::size_t pos = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t end = k < 2 ? text.find(',', pos) : text.size();
    const std::string item = end == std::string::npos ? "" : text.substr(pos, end - pos);
    std::size_t used = 0;
    try {
      x[k] = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size()) {
      fail("twist: --noise must be three numbers Q,P,V (e.g. 0.001,0.001,0.01), got '", text, "'");
    }
    pos = end + 1;
  }
  m.sigma_angle = x[0];
  m.sigma_position = x[1];
  m.sigma_velocity = x[2];
}

}  // namespace

void addTwistCommand(CLI::App& app) {
  struct Options {
    std::string out = "out/twist";
    std::string noise = "0,0,0";
    int noise_seed = 1;
    bool no_plot = false, no_render = false, video = false;
    TwistSettings s;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "twist", "Whole-body twisting of ANYmal on four feet, simulated in MuJoCo (paper 4.3)");
  auto t = std::make_shared<OptionTable>(cmd, "twist");
  t->addSettings(twistSettingsTable(), o->s);
  t->add("--out", "out", o->out, "output directory");
  t->add("--noise", "noise", o->noise,
         "measurement noise Q,P,V: joint and base angles [rad], base position [m], velocities");
  t->add("--noise-seed", "noise_seed", o->noise_seed, "seed of the measurement noise");
  cmd->add_flag("--inequalities", o->s.inequalities,
                "friction cones, unilateral normal forces and ANYmal's torque limits in the problem");
  cmd->add_flag("--no-plot", o->no_plot, "do not draw fig4.png and fig5.png");
  cmd->add_flag("--no-render", o->no_render, "do not render snapshots");
  cmd->add_flag("--video", o->video, "write OUT/video.mp4 (MuJoCo offscreen rendering, encoded by ffmpeg)");
  cmd->callback([o, t] {
    t->applyConfig();
    parseNoise(o->noise, o->s.measurement);
    if (o->noise_seed < 0) fail("twist: --noise-seed must be >= 0, got ", o->noise_seed);
    o->s.measurement.seed = static_cast<unsigned>(o->noise_seed);
    if (o->video) o->s.video.path = o->out + "/video.mp4";
    validate(o->s);  // before anything is written
    const OutputFolder folder(o->out);
    std::cerr << "twist (" << solverKindName(o->s.solver) << "): " << o->s.duration << " s of simulated time at "
              << 1.0 / o->s.sampling_period << " Hz, writing " << o->out << "\n";
    std::vector<TwistRow> log;
    const TwistSummary r = runTwist(o->s, &log, &std::cerr, o->no_render ? "" : o->out);
    writeTwist(o->out, o->s, r, log);
    drawLogFigures(!o->no_plot, "plot_twist.py", o->out, {"fig4.png", "fig5.png"});
    // A video that failed during the run: the log and summary are written, the run is not ok.
    if (!r.video.error.empty()) fail(r.video.error);
    std::cout << std::setprecision(4) << "\nANYmal twisting, " << o->s.duration << " s:\n"
              << "  success " << (r.success ? "yes" : "no") << " (" << r.status << ")\n"
              << "  yaw RMS error " << r.yaw_rms_error_rad << " rad, amplitude "
              << r.yaw_amplitude_rad << " rad (reference " << o->s.yaw_amplitude << ")\n"
              << "  base height " << r.min_base_height_m << " .. " << r.max_base_height_m
              << " m, max foot slip " << r.max_foot_slip_m << " m\n"
              << "  update: mean " << r.mean_update_ms << " ms, median " << r.median_update_ms
              << ", p99 " << r.p99_update_ms << ", max " << r.max_update_ms << " (paper: 83 ms)\n"
              << "  at the start of the updates: mean ||F|| " << r.mean_residual_norm_before_update
              << ", mean contact error " << r.mean_contact_error_before_update_m << " m, "
              << r.updates << " updates\n"
              << "  final base height " << r.final_base_height_m << " m, max |tau| commanded "
              << r.max_commanded_torque_nm << " N m, applied " << r.max_applied_torque_nm << " N m, " << r.torque_limit_periods
              << " periods past the torque limit\n";
  });
}
#endif

}  // namespace idmpc::apps
