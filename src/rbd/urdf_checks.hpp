#pragma once

// What the URDF loader reports and checks beyond the file's own elements (private to
// idmpc_rbd, for urdf.cpp): its warnings, and the checks of the model it built, the merged
// bodies and the dynamics at the neutral configuration (docs/conventions.md, "Models and URDF").

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/rbd/model.hpp"
#include "idmpc/rbd/urdf.hpp"

namespace idmpc::detail {

// What the loader reports as odd but usable: printed once, kept in the model, or an error
// under UrdfOptions::strict.
class Warnings {
 public:
  Warnings(Model& model, const UrdfOptions& options, const std::string& source)
      : model_(model), options_(options), source_(source) {}
  template <typename... Args>
  void add(const Args&... args) {
    std::ostringstream os;
    os << "URDF '" << source_ << "': ";
    appendAll(os, args...);
    if (options_.strict) fail(os.str(), " (strict: warnings are errors)");
    if (options_.print_warnings) std::cerr << "idmpc: warning: " << os.str() << "\n";
    model_.load_warnings.push_back(os.str());
  }

 private:
  Model& model_;
  const UrdfOptions& options_;
  const std::string& source_;
};

/// The checks of the model loaded from URDF `source`, in this order: each moving body, with
/// the links merged into it (body_links[i - 1] for body i), has a positive semi-definite
/// rotational inertia; every moving subtree has a mass; the mass matrix is not singular; and at
/// the neutral configuration the dynamics are finite and M is positive definite. An
/// idmpc::Error names the first that fails.
void checkLoadedModel(const Model& model, const std::vector<std::vector<std::string>>& body_links,
                      const std::string& source);

}  // namespace idmpc::detail
