// `idmpc main`: the README's main job. The paper's swing-up by C/GMRES (ID), C/GMRES (FD) and
// the Ipopt baseline, each written to OUT/swingup-<formulation>/, then a comparison table.

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "experiments/swingup_experiment.hpp"

namespace idmpc::apps {

SwingUpSummary runSwingUpCommand(SwingUpSettings s, const std::string& out, bool plot);
void printSwingUpTable(const std::vector<SwingUpSummary>& rows, std::ostream& os);

void addMainCommand(CLI::App& app) {
  auto out = std::make_shared<std::string>("out");
  auto duration = std::make_shared<double>(10.0);
  CLI::App* cmd = app.add_subcommand(
      "main", "The main job: the swing-up by C/GMRES (ID), C/GMRES (FD) and Ipopt, compared");
  cmd->add_option("--out", *out, "output directory")->capture_default_str();
  cmd->add_option("--duration", *duration, "simulated time per run [s]")->capture_default_str();
  cmd->callback([out, duration] {
    std::vector<SwingUpSummary> rows;
    for (Formulation f : {Formulation::InverseDynamics, Formulation::ForwardDynamics,
                          Formulation::Ipopt}) {
      SwingUpSettings s;
      s.formulation = f;
      s.duration = *duration;
      rows.push_back(runSwingUpCommand(s, *out + "/swingup-" + formulationName(f), true));
    }
    std::cout << "\nSwing-up of the four-link arm (joint 4 passive), " << *duration
              << " s at 1 kHz; the paper: C/GMRES (ID) swings up, C/GMRES (FD) fails, mean "
                 "update 0.89 / 1.37 / 5.05 ms (ID / FD / Ipopt, i5 2.0 GHz).";
    printSwingUpTable(rows, std::cout);
    if (rows.size() == 3 && rows[0].mean_update_ms > 0.0) {
      std::cout << "\nFD / ID mean update: " << rows[1].mean_update_ms / rows[0].mean_update_ms
                << "x, Ipopt / ID: " << rows[2].mean_update_ms / rows[0].mean_update_ms << "x\n";
    }
  });
}

}  // namespace idmpc::apps
