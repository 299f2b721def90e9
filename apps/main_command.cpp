// `idmpc main`: the README's main job. The paper's swing-up by C/GMRES (ID), C/GMRES (FD) and
// the Ipopt baseline in both transcriptions (docs/experiments.md, "Ipopt transcriptions"),
// each written to OUT/swingup-<formulation>[-<solver>]/ (no suffix for C/GMRES), then a
// comparison table.

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "options.hpp"
#include "idmpc/error.hpp"
#include "idmpc/experiments/settings_checks.hpp"
#include "idmpc/experiments/swingup_experiment.hpp"

namespace idmpc::apps {

using namespace idmpc::experiments;

SwingUpSummary runSwingUpCommand(SwingUpSettings s, const std::string& out, bool plot);
void printSwingUpTable(const std::vector<SwingUpSummary>& rows, std::ostream& os);

void addMainCommand(CLI::App& app) {
  auto out = std::make_shared<std::string>("out");
  auto duration = std::make_shared<double>(10.0);
  auto ipopt_duration = std::make_shared<double>(2.0);
  CLI::App* cmd = app.add_subcommand(
      "main", "The main job: the swing-up by C/GMRES (ID), C/GMRES (FD) and Ipopt (multiple and single "
      "shooting), compared");
  cmd->add_option("--out", *out, "output directory")->capture_default_str()->check(nonEmptyValue());
  cmd->add_option("--duration", *duration, "simulated time of the C/GMRES runs [s]")
      ->capture_default_str()
      ->check(nonEmptyValue());
  cmd->add_option("--ipopt-duration", *ipopt_duration,
                  "simulated time of the two Ipopt runs [s] (their updates take 10-1000x longer)")
      ->capture_default_str()
      ->check(nonEmptyValue());
  cmd->callback([out, duration, ipopt_duration] {
    // An empty --out would put the runs at the filesystem root ("/swingup-id").
    if (out->empty()) fail("main: the output folder (--out) must not be empty");
    // Each duration by its own option: validate(SwingUpSettings) below knows only the
    // swing-up's --duration (docs/experiments.md, "At least one update").
    const double period = SwingUpSettings{}.sampling_period;
    checks::loop("main", *duration, period, "the C/GMRES runs' duration (--duration)",
                 "the sampling period");
    checks::loop("main", *ipopt_duration, period, "the Ipopt runs' duration (--ipopt-duration)",
                 "the sampling period");
    std::vector<SwingUpSettings> runs(5);
    runs[0].formulation = Formulation::InverseDynamics;
    runs[1].formulation = Formulation::ForwardDynamics;
    runs[2].formulation = Formulation::InverseDynamics;  // Ipopt on the multiple-shooting problem
    runs[3].formulation = Formulation::ForwardDynamics;  // Ipopt by the paper's single shooting
    runs[2].solver = runs[3].solver = SolverKind::Ipopt;
    runs[4].formulation = Formulation::InverseDynamics;  // the Newton real-time iteration
    runs[4].solver = SolverKind::Newton;
    for (SwingUpSettings& s : runs) {
      s.duration = s.solver == SolverKind::Ipopt ? *ipopt_duration : *duration;
      validate(s);  // all of them before the first run writes anything
    }
    std::vector<SwingUpSummary> rows;
    for (const SwingUpSettings& s : runs) {
      std::string dir = *out + "/swingup-" + formulationName(s.formulation);
      if (s.solver != SolverKind::CGmres) dir += std::string("-") + solverKindName(s.solver);
      rows.push_back(runSwingUpCommand(s, dir, true));
    }
    std::cout << "\nSwing-up of the four-link arm (joint 4 passive) at 1 kHz, " << *duration
              << " s for C/GMRES, the first " << *ipopt_duration
              << " s for Ipopt (success needs the full run). The paper: C/GMRES (ID) swings up, "
                 "C/GMRES (FD) fails; mean update 0.89 / 1.37 / 5.05 ms (ID / FD / Ipopt, i5 "
                 "2.0 GHz; its Ipopt is single shooting). The last row is the Newton real-time "
                 "iteration on the same problem (docs/newton.md). Timings are over the updates that ran.";
    printSwingUpTable(rows, std::cout);
    if (rows[0].mean_update_ms > 0.0) {
      const double id = rows[0].mean_update_ms;
      std::cout << "\nFD / ID mean update: " << rows[1].mean_update_ms / id
                << "x, Ipopt (multiple shooting) / ID: " << rows[2].mean_update_ms / id
                << "x, Ipopt (single shooting) / ID: " << rows[3].mean_update_ms / id
                << "x, Newton (ID) / C/GMRES (ID): " << rows[4].mean_update_ms / id << "x\n";
    }
  });
}

}  // namespace idmpc::apps
