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
  std::string out = "out/swingup";
  bool no_plot = false, video = false;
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
  t->addSettings(swingUpSettingsTable(), o->s);
  t->add("--out", "out", o->out, "output directory");
  cmd->add_flag("--no-plot", o->no_plot, "do not draw swingup.png");
  cmd->add_flag("--video", o->video,
                "write OUT/video.mp4 (MuJoCo offscreen rendering of arm_view.xml, encoded by ffmpeg)");
  cmd->callback([o, t] {
    t->applyConfig();
    if (o->video) o->s.video.path = o->out + "/video.mp4";
    const SwingUpSummary r = runSwingUpCommand(o->s, o->out, !o->no_plot);
    printSwingUpTable({r}, std::cout);
  });
}

}  // namespace idmpc::apps
