// idmpc: the command-line program. Each subcommand lives in its own file.

#include <iostream>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "idmpc/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"idmpc: inverse-dynamics-based NMPC for rigid-body robots"};
  app.require_subcommand(1);
  idmpc::apps::addInfoCommand(app);
  idmpc::apps::addSwingUpCommand(app);
  idmpc::apps::addSweepCommand(app);
  idmpc::apps::addTwistCommand(app);
  idmpc::apps::addMainCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const idmpc::Error& e) {
    std::cerr << "idmpc: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
