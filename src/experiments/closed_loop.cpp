#include "idmpc/experiments/closed_loop.hpp"

namespace idmpc::experiments {

std::string LoopStats::status() const {
  if (!plant_failure.empty()) return "plant failure: " + plant_failure;
  return failures == 0 ? std::string("ok") : "failure at t = " + std::to_string(first_failure_t);
}

}  // namespace idmpc::experiments
