// `idmpc swingup`: the paper's first experiment, with every setting from the command line or
// a YAML file (--config; keys as in the option table below, e.g. `kmax: 5`).

#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "options.hpp"
#include "idmpc/experiments/settings_checks.hpp"
#include "idmpc/experiments/swingup_experiment.hpp"
#include "idmpc/error.hpp"
#include "output.hpp"

namespace idmpc::apps {

using namespace idmpc::experiments;

namespace {
struct SwingUpOptions {
  std::string formulation = "id";
  std::string solver = "cgmres";
  std::string out = "out/swingup";
  bool no_plot = false, video = false;
  std::string derivatives = "vjp";
  SwingUpSettings s;
};

}  // namespace

void printSwingUpTable(const std::vector<SwingUpSummary>& rows, std::ostream& os) {
  os << "\n| formulation | solver | success | upright from [s] | final |q| [rad] | mean update [ms] "
        "| median | p99 | max | mean residual before update | updates |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SwingUpSummary& r : rows) {
    os << "| " << r.formulation << " | " << r.solver << " | "
       << (r.success ? "yes" : "no") << " | "
       << (r.time_to_upright_s >= 0 ? std::to_string(r.time_to_upright_s) : std::string("-"))
       << " | " << std::setprecision(3) << r.final_q_error << " | " << std::fixed
       << std::setprecision(3) << r.mean_update_ms << " | " << r.median_update_ms << " | "
       << r.p99_update_ms << " | " << r.max_update_ms << " | " << std::scientific
       << std::setprecision(2) << r.mean_residual_norm_before_update << std::defaultfloat << " | "
       << r.updates << " |\n";
  }
}

SwingUpSummary runSwingUpCommand(SwingUpSettings s, const std::string& out, bool plot) {
  validate(s);  // before anything is written
  const OutputFolder folder(out);
  std::vector<SwingUpRow> log;
  std::cerr << "swingup: " << formulationName(s.formulation) << " (" << solverKindName(s.solver) << "), "
            << s.duration
            << " s of simulated time, writing " << out << "\n";
  const SwingUpSummary r = runSwingUp(s, &log, &std::cerr);
  writeSwingUp(out, s, r, log);
  recordFigures(out + "/summary.json",
                plot ? plotFigures("plot_swingup.py", out + "/log.csv", out + "/swingup.png",
                                   {"swingup.png"})
                     : std::vector<Figure>{{"swingup.png", false, "--no-plot"}});
  // A video that failed during the run: the log and summary are written, the run is not ok.
  if (!r.video.error.empty()) fail(r.video.error);
  return r;
}

void addSwingUpCommand(CLI::App& app) {
  auto o = std::make_shared<SwingUpOptions>();
  CLI::App* cmd = app.add_subcommand(
      "swingup", "Swing-up of the four-link arm with a passive tip joint (paper section 4.1)");
  auto t = std::make_shared<OptionTable>(cmd, "swingup");
  SwingUpSettings& s = o->s;
  t->add("--formulation", "formulation", o->formulation, "id (inverse dynamics) or fd (forward dynamics)");
  t->add("--solver", "solver", o->solver,
         "cgmres, newton (the Newton real-time iteration) or ipopt (the baseline: multiple shooting with "
         "--formulation id, the paper's single shooting with fd)");
  t->add("--newton-iterations", "newton_iterations", s.newton_iterations,
         "Newton iterations per update (--solver newton)");
  t->add("--threads", "threads", s.threads, "threads for the stage evaluations (0: all cores)");
  t->add("--duration", "duration", s.duration, "simulated time [s]");
  t->add("--out", "out", o->out, "output directory");
  t->add("--N", "N", s.N, "horizon stages");
  t->add("--kmax", "kmax", s.kmax, "GMRES iterations per update");
  t->add("--Tf", "Tf", s.Tf, "final horizon length [s]");
  t->add("--alpha", "alpha", s.alpha, "horizon growth rate [1/s]");
  t->add("--dt", "sampling_period", s.sampling_period, "sampling period [s]");
  t->add("--h", "h", s.h, "forward-difference step");
  t->add("--zeta", "zeta", s.zeta, "continuation stabilisation (0: 1/dt)");
  t->add("--Qq", "Qq", s.Qq, "configuration weight");
  t->add("--Qv", "Qv", s.Qv, "velocity weight");
  t->add("--Qa", "Qa", s.Qa, "acceleration weight");
  t->add("--R", "R", s.R, "torque weight");
  t->add("--q0", "q0", s.q0, "initial configuration (4 angles from upright)");
  t->add("--ipopt-tol", "ipopt_tol", s.ipopt_tol, "Ipopt tolerance");
  t->add("--derivatives", "derivatives", o->derivatives, "vjp or matrix");
  t->add("--plant", "plant", s.plant, "rbd (ABA + RK4) or mujoco");
  t->add("--mass-scale", "mass_scale", s.mass_scale,
         "the simulated tip link's mass times this (the controller's model keeps 1)");
  t->add("--push", "push", s.push_force, "push on the tip link along x [N] for 0.1 s");
  t->add("--push-time", "push_time", s.push_time, "start of the push [s]");
  t->add("--torque-limit", "torque_limit", s.torque_limit,
         "|u| <= this on the actuated joints [N m], enforced by the solver (0: none)");
  t->add("--barrier-weight", "barrier_weight", s.barrier_weight,
         "C/GMRES: the relaxed barrier's weight on the torque limit in the stage cost");
  t->add("--barrier-delta", "barrier_delta", s.barrier_delta,
         "C/GMRES: below this margin to the limit [N m] the barrier is quadratic");
  t->add("--video-fps", "video_fps", s.video.fps,
         "--video: target frame rate (a frame every round(1/(fps dt)) periods, played in real time)");
  cmd->add_flag("--no-plot", o->no_plot, "do not draw swingup.png");
  cmd->add_flag("--video", o->video,
                "write OUT/video.mp4 (MuJoCo offscreen rendering of arm_view.xml, encoded by ffmpeg)");
  cmd->callback([o, t] {
    t->applyConfig();
    o->s.derivatives_vjp = parseDerivatives("swingup", o->derivatives);
    o->s.formulation = parseFormulation(o->formulation);
    o->s.solver = parseSolverKind(o->solver);
    if (o->video) o->s.video.path = o->out + "/video.mp4";
    const SwingUpSummary r = runSwingUpCommand(o->s, o->out, !o->no_plot);
    printSwingUpTable({r}, std::cout);
  });
}

}  // namespace idmpc::apps
