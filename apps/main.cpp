// idmpc: the command-line program. Each subcommand lives in its own file.
//
// Exit codes: 0 success; 2 bad input (an option, a file, a model: `idmpc: error: ...`); 1 a
// bug inside idmpc (`idmpc: internal error: ...`): an exception that is not idmpc::Error
// means a check is missing, and the message asks for a report.

#include <filesystem>
#include <iostream>
#include <new>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "idmpc/error.hpp"

namespace {

int internalError(const char* what) {
  std::cerr << "idmpc: internal error: " << what
            << "\nThis is a bug in idmpc, not in your input; please report it with the command "
               "line that caused it.\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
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
    }
  } catch (const idmpc::Error& e) {
    std::cerr << "idmpc: error: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // The file system refused something the user asked for (a folder, a file).
    std::cerr << "idmpc: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "idmpc: error: out of memory (sizes are checked up front; this run needs more "
                 "than the machine gives)\n";
    return 2;
  } catch (const std::exception& e) {
    return internalError(e.what());
  } catch (...) {
    return internalError("an exception of unknown type");
  }
  return 0;
}
