// `idmpc main`: the README's main job. The paper's swing-up by C/GMRES (ID), C/GMRES (FD) and
// the Ipopt baseline, each written to OUT/swingup-<formulation>/, then a comparison table.

#include <iostream>
#include <memory>

#include "commands.hpp"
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
      "main", "The main job: the swing-up by C/GMRES (ID), C/GMRES (FD) and Ipopt, compared");
  cmd->add_option("--out", *out, "output directory")->capture_default_str();
  cmd->add_option("--duration", *duration, "simulated time of the C/GMRES runs [s]")
      ->capture_default_str();
  cmd->add_option("--ipopt-duration", *ipopt_duration,
                  "simulated time of the Ipopt run [s] (its updates take 10-1000x longer)")
      ->capture_default_str();
  cmd->callback([out, duration, ipopt_duration] {
    // An empty --out would put the runs at the filesystem root ("/swingup-id").
    if (out->empty()) fail("main: the output folder (--out) must not be empty");
    std::vector<SwingUpSettings> runs;
    for (Formulation f : {Formulation::InverseDynamics, Formulation::ForwardDynamics,
                          Formulation::Ipopt}) {
      SwingUpSettings s;
      s.formulation = f;
      s.duration = f == Formulation::Ipopt ? *ipopt_duration : *duration;
      validate(s);  // all three before the first run writes anything
      runs.push_back(s);
    }
    std::vector<SwingUpSummary> rows;
    for (const SwingUpSettings& s : runs) {
      rows.push_back(
          runSwingUpCommand(s, *out + "/swingup-" + formulationName(s.formulation), true));
    }
    std::cout << "\nSwing-up of the four-link arm (joint 4 passive) at 1 kHz, " << *duration
              << " s for C/GMRES, the first " << *ipopt_duration
              << " s for Ipopt (success needs the full run). The paper: C/GMRES (ID) swings up, "
                 "C/GMRES (FD) fails; mean update 0.89 / 1.37 / 5.05 ms (ID / FD / Ipopt, i5 "
                 "2.0 GHz). Timings are over the updates that ran.";
    printSwingUpTable(rows, std::cout);
    if (rows.size() == 3 && rows[0].mean_update_ms > 0.0) {
      std::cout << "\nFD / ID mean update: " << rows[1].mean_update_ms / rows[0].mean_update_ms
                << "x, Ipopt / ID: " << rows[2].mean_update_ms / rows[0].mean_update_ms << "x\n";
    }
  });
}

}  // namespace idmpc::apps
