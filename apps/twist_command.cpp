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
  CLI::App* cmd = app.add_subcommand(
      "twist", "Whole-body twisting of ANYmal on four feet, simulated in MuJoCo (paper 4.3)");
  cmd->allow_extras();
  cmd->callback([] {
    fail("twist needs MuJoCo, and this idmpc was built without it (install libmujoco-dev and "
         "libqhull-dev, then rebuild)");
  });
}
#else
using namespace idmpc::experiments;

void addTwistCommand(CLI::App& app) {
  struct Options {
    std::string out = "out/twist";
    std::string derivatives = "vjp";
    bool no_plot = false, no_render = false;
    TwistSettings s;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "twist", "Whole-body twisting of ANYmal on four feet, simulated in MuJoCo (paper 4.3)");
  auto t = std::make_shared<OptionTable>(cmd, "twist");
  t->add("--duration", "duration", o->s.duration, "simulated time [s]");
  t->add("--out", "out", o->out, "output directory");
  t->add("--N", "N", o->s.N, "horizon stages");
  t->add("--kmax", "kmax", o->s.kmax, "GMRES iterations per update");
  t->add("--Tf", "Tf", o->s.Tf, "final horizon length [s]");
  t->add("--alpha", "alpha", o->s.alpha, "horizon growth rate [1/s]");
  t->add("--dt", "sampling_period", o->s.sampling_period, "sampling period [s]");
  t->add("--terminal-weight", "terminal_weight", o->s.terminal_weight,
         "terminal cost = the stage cost's q and v terms times this");
  t->add("--kv", "k_v", o->s.k_v, "Baumgarte velocity gain");
  t->add("--kq", "k_q", o->s.k_q, "Baumgarte position gain");
  t->add("--sim-dt", "sim_timestep", o->s.sim_timestep, "MuJoCo time step [s]");
  t->add("--yaw-amplitude", "yaw_amplitude", o->s.yaw_amplitude, "yaw amplitude [rad]");
  t->add("--threads", "threads", o->s.threads, "threads for the stage evaluations (0: all cores)");
  t->add("--derivatives", "derivatives", o->derivatives, "vjp or matrix");
  cmd->add_flag("--no-plot", o->no_plot, "do not draw fig4.png and fig5.png");
  cmd->add_flag("--no-render", o->no_render, "do not render snapshots");
  cmd->callback([o, t] {
    t->applyConfig();
    if (o->derivatives != "vjp" && o->derivatives != "matrix") {
      fail("twist: --derivatives must be vjp or matrix, got '", o->derivatives, "'");
    }
    o->s.derivatives_vjp = o->derivatives == "vjp";
    validate(o->s);  // before anything is written
    prepareOutputDirectory(o->out);
    std::cerr << "twist: " << o->s.duration << " s of simulated time at "
              << 1.0 / o->s.sampling_period << " Hz, writing " << o->out << "\n";
    std::vector<TwistRow> log;
    const TwistSummary r = runTwist(o->s, &log, &std::cerr, o->no_render ? "" : o->out);
    writeTwist(o->out, o->s, r, log);
    const std::vector<std::string> files = {"fig4.png", "fig5.png"};
    std::vector<Figure> figures;
    if (o->no_plot) {
      for (const std::string& f : files) figures.push_back({f, false, "--no-plot"});
    } else {
      figures = plotFigures("plot_twist.py", o->out + "/log.csv", o->out, files);
    }
    recordFigures(o->out + "/summary.json", figures);
    std::cout << std::setprecision(4) << "\nANYmal twisting, " << o->s.duration << " s:\n"
              << "  success " << (r.success ? "yes" : "no") << " (" << r.status << ")\n"
              << "  yaw RMS error " << r.yaw_rms_error_rad << " rad, amplitude "
              << r.yaw_amplitude_rad << " rad (reference " << o->s.yaw_amplitude << ")\n"
              << "  base height " << r.min_base_height_m << " .. " << r.max_base_height_m
              << " m, max foot slip " << r.max_foot_slip_m << " m\n"
              << "  update: mean " << r.mean_update_ms << " ms, median " << r.median_update_ms
              << ", p99 " << r.p99_update_ms << ", max " << r.max_update_ms << " (paper: 83 ms)\n"
              << "  mean ||F|| " << r.mean_residual_norm << ", mean contact error "
              << r.mean_contact_error_m << " m, " << r.updates << " updates\n";
  });
}
#endif

}  // namespace idmpc::apps
