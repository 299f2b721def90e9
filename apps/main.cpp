// idmpc: the command-line program. Each subcommand lives in its own file.
//
// Exit codes: 0 success; 2 bad input (an option, a file, a model: `idmpc: error: ...`); 1 a
// bug inside idmpc (`idmpc: internal error: ...`): an exception that is not idmpc::Error
// means a check is missing, and the message asks for a report.

#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "guard.hpp"
#include "idmpc/error.hpp"

namespace {

// The first argument names a command unless it is an option (--help). CLI11 alone would say
// only "A subcommand is required" for a misspelt one (README, "Option values").
void checkCommandName(const CLI::App& app, int argc, char** argv) {
  std::string names;
  bool known = false;
  for (const CLI::App* cmd : app.get_subcommands([](const CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + cmd->get_name();
    known = known || (argc > 1 && cmd->get_name() == argv[1]);
  }
  if (argc < 2) idmpc::fail("no command given (the commands: ", names, ")");
  if (!known && argv[1][0] != '-') {
    idmpc::fail("unknown command '", argv[1], "' (the commands: ", names, ")");
  }
}

}  // namespace

int main(int argc, char** argv) {
  return idmpc::apps::runGuarded(std::cerr, [&]() -> int {
    CLI::App app{"idmpc: inverse-dynamics-based NMPC for rigid-body robots"};
    app.require_subcommand(1);
    idmpc::apps::addInfoCommand(app);
    idmpc::apps::addSwingUpCommand(app);
    idmpc::apps::addSweepCommand(app);
    idmpc::apps::addTwistCommand(app);
    idmpc::apps::addWalkCommand(app);
    idmpc::apps::addMainCommand(app);
    checkCommandName(app, argc, argv);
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
    }
    return 0;
  });
}
