#include "guard.hpp"

#include <exception>
#include <filesystem>
#include <new>
#include <ostream>
#include <string>

#include "idmpc/error.hpp"

namespace idmpc::apps {
namespace {

struct Outcome {
  int exit_code;
  std::string message;
};

Outcome badInput(const std::string& what) { return {2, "idmpc: error: " + what + "\n"}; }

Outcome internalError(const std::string& what) {
  return {1, "idmpc: internal error: " + what +
                 "\nThis is a bug in idmpc, not in your input; please report it with the "
                 "command line that caused it.\n"};
}

// Called inside a catch block: names the exception in flight.
Outcome classifyCurrentException() {
  try {
    throw;
  } catch (const Error& e) {
    return badInput(e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    // The file system refused something the user asked for (a folder, a file).
    return badInput(e.what());
  } catch (const std::bad_alloc&) {
    return badInput("out of memory (sizes are checked up front; this run needs more than the "
                    "machine gives)");
  } catch (const std::exception& e) {
    return internalError(e.what());
  } catch (...) {
    return internalError("an exception of unknown type");
  }
}

}  // namespace

int runGuarded(std::ostream& err, const std::function<int()>& body) noexcept {
  Outcome outcome{0, {}};
  try {
    return body();
  } catch (...) {
    try {
      outcome = classifyCurrentException();
    } catch (...) {
      // Building the message ran out of memory: the exit code still says what happened.
      outcome = {2, {}};
    }
  }
  try {
    err << outcome.message << std::flush;
  } catch (...) {
    // A stream that cannot be written (a closed stderr): the exit code still says it.
  }
  return outcome.exit_code;
}

}  // namespace idmpc::apps
