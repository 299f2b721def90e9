#pragma once

// The relaxed logarithmic barrier by which C/GMRES enforces the inequality terms
// (docs/inequalities.md, "C/GMRES: relaxed barrier"): every row g_r >= 0 of a stage adds
// weight * B(g_r) to the stage cost L_i, so that the augmented cost (23) weighs it by dtau
// like the rest of L_i. B is -log g above delta and, below it, the quadratic that meets -log g
// at delta with the same value, slope and curvature (Hauser and Saccon 2006, their relaxed
// barrier with k = 2; Feller and Ebenbauer 2017 for its use in MPC). B is therefore C2 and
// defined for every g, also for g <= 0, which a continuation method needs: its Euler steps
// (36) and its forward differences may leave the feasible set for a moment.

#include <cmath>

#include "idmpc/error.hpp"

namespace idmpc {

struct RelaxedBarrier {
  /// The barrier's weight in the stage cost (the cost's units per unit of -log g).
  double weight = 3e-2;
  /// Where -log g gives way to the quadratic, in the units of g (N m for a torque limit,
  /// N for a contact force, rad or rad/s for joint limits).
  double delta = 1.0;

  /// idmpc::Error naming `who` and the parameter unless 0 < weight < inf and 0 < delta < inf.
  void check(const char* who) const {
    if (!(weight > 0.0) || !std::isfinite(weight)) {
      fail(who, ": the relaxed barrier's weight (barrier.weight) must be positive and finite, got ", weight);
    }
    if (!(delta > 0.0) || !std::isfinite(delta)) {
      fail(who, ": the relaxed barrier's delta (barrier.delta) must be positive and finite, got ", delta);
    }
  }

  /// weight * B(g).
  double value(double g) const {
    if (g >= delta) return -weight * std::log(g);
    const double r = (g - 2.0 * delta) / delta;
    return weight * (0.5 * (r * r - 1.0) - std::log(delta));
  }

  /// weight * B'(g): -weight / g above delta, weight (g - 2 delta) / delta^2 below.
  double derivative(double g) const {
    if (g >= delta) return -weight / g;
    return weight * (g - 2.0 * delta) / (delta * delta);
  }

  /// weight * B''(g): weight / g^2 above delta, weight / delta^2 below.
  double curvature(double g) const {
    if (g >= delta) return weight / (g * g);
    return weight / (delta * delta);
  }
};

}  // namespace idmpc
