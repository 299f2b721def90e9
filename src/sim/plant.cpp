#include "idmpc/sim/plant.hpp"

#include <cmath>

#include "idmpc/error.hpp"

namespace idmpc {

void Plant::setEffortLimit(const VectorX& limit) {
  const auto nv = static_cast<int>(v().size());
  if (limit.size() != nv) fail("Plant::setEffortLimit: need ", nv, " entries, got ", limit.size());
  for (int k = 0; k < nv; ++k) {
    if (!(limit[k] >= 0.0)) fail("Plant::setEffortLimit: entry ", k, " = ", limit[k], " must be >= 0");
  }
  effort_limit_ = limit;
}

const VectorX& Plant::saturate(const VectorX& tau, const std::vector<int>& unactuated) {
  applied_ = tau;
  if (effort_limit_.size() == tau.size()) applied_ = tau.cwiseMax(-effort_limit_).cwiseMin(effort_limit_);
  for (int k : unactuated) applied_[k] = 0.0;
  return applied_;
}

}  // namespace idmpc
