// `idmpc sweep`: the paper's Tables 1 and 2.

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "options.hpp"
#include "idmpc/experiments/settings_checks.hpp"
#include "idmpc/experiments/solver_choice.hpp"
#include "idmpc/experiments/sweep_experiment.hpp"
#include "idmpc/error.hpp"
#include "output.hpp"

namespace idmpc::apps {

using namespace idmpc::experiments;

void addSweepCommand(CLI::App& app) {
  struct Options {
    std::string out = "out/sweep";
    std::string solver = "cgmres";
    bool no_plot = false;
    SweepSettings s;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "ID versus FD time per update against the number of joints (paper section 4.2)");
  auto t = std::make_shared<OptionTable>(cmd, "sweep");
  t->addSettings(sweepSettingsTable(), o->s);
  t->add("--out", "out", o->out, "output directory");
  t->add("--solver", "solver", o->solver,
         "cgmres (ID and FD cells), newton (the Newton real-time iteration, ID and FD cells) or both");
  cmd->add_flag("--no-plot", o->no_plot, "do not draw sweep.png");
  cmd->callback([o, t] {
    t->applyConfig();
    if (o->solver == "both") {
      o->s.cgmres = o->s.newton = true;
    } else {
      const SolverKind k = parseSolverKind(o->solver);
      if (k == SolverKind::Ipopt) fail("sweep: --solver is cgmres, newton or both (the sweep times the library's solvers)");
      o->s.cgmres = k == SolverKind::CGmres;
      o->s.newton = k == SolverKind::Newton;
    }
    validate(o->s);  // before anything is written
    const OutputFolder folder(o->out);
    const SweepResult r = runSweep(o->s, &std::cerr);
    writeSweep(o->out, o->s, r);
    recordFigures(o->out + "/summary.json",
                  o->no_plot ? std::vector<Figure>{{"sweep.png", false, "--no-plot"}}
                             : plotFigures("plot_sweep.py", o->out + "/summary.json",
                                           o->out + "/sweep.png", {"sweep.png"}));
    std::cout << sweepTables(o->s, r);
    std::cout << "\nWrote " << o->out << "/summary.json, tables.md"
              << (o->no_plot ? "" : ", sweep.png") << "\n";
  });
}

}  // namespace idmpc::apps
