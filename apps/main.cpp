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
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // A wrong option or value is bad input like any other: one error line and exit 2.
    std::cerr << "idmpc: error: " << e.what() << " (run with --help for the options)\n";
    return 2;
  } catch (const idmpc::Error& e) {
    std::cerr << "idmpc: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    // Anything a dependency throws (filesystem, YAML, allocation): still a clean exit 2.
    std::cerr << "idmpc: error: " << e.what() << "\n";
    return 2;
  } catch (...) {
    std::cerr << "idmpc: error: unknown failure\n";
    return 2;
  }
  return 0;
}
