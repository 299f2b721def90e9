#include "idmpc/solvers/horizon_law.hpp"

#include "idmpc/error.hpp"

namespace idmpc {

void HorizonLaw::check(const char* owner) const {
  if (!(Tf > 0.0) || !std::isfinite(Tf)) fail(owner, ": horizon.Tf must be positive and finite, got ", Tf);
  if (!(alpha >= 0.0) || !std::isfinite(alpha)) fail(owner, ": horizon.alpha must be finite and >= 0, got ", alpha);
  if (!(floor >= 0.0 && floor <= Tf)) fail(owner, ": horizon.floor must be in [0, Tf = ", Tf, "], got ", floor);
}

}  // namespace idmpc
