#pragma once

// The horizon length of eq. (37), the one law every MPC solver of idmpc uses:
//   T(t) = max(floor, Tf (1 - exp(-alpha t))),  alpha = 0: T = Tf at every t.
// A growing horizon (alpha > 0) lets C/GMRES start from the trivial solution of T = 0; the
// Newton real-time iteration starts from a solved problem and keeps alpha = 0 by default.
// The floor keeps a problem of positive length for solvers that need one (docs/newton.md).

#include <cmath>

namespace idmpc {

struct HorizonLaw {
  double Tf = 1.0;     ///< final horizon length, s (> 0, finite)
  double alpha = 1.0;  ///< growth rate, 1/s (>= 0, finite; 0: the fixed horizon Tf)
  double floor = 0.0;  ///< the shortest horizon, s (in [0, Tf])

  /// T(t) of eq. (37).
  double at(double t) const {
    const double T = alpha == 0.0 ? Tf : Tf * (1.0 - std::exp(-alpha * t));
    return T > floor ? T : floor;
  }
  /// Throws idmpc::Error naming `owner` and the field when a value is out of its range.
  void check(const char* owner) const;
};

}  // namespace idmpc
