#pragma once

// Checks shared by the tests of both multiple-shooting problems (docs/newton.md): that an
// LqProblem is the linearisation of its problem at an iterate.

#include <random>

#include "idmpc/ocp/shooting_problem.hpp"

namespace idmpc::test {

/// The Riccati step of lq (a problem of ms's sizes) equals the dense KKT solution to 1e-9
/// relative: increments and multipliers.
void expectRiccatiEqualsDenseKkt(const ShootingProblem& ms, const LqProblem& lq);

/// lq = the linearisation of ms at z for (t, x, horizon). Its gradient gives the
/// objective's directional derivative along a random direction (central differences of
/// ms.evaluate along the retraction), to 1e-6 relative.
void expectObjectiveSlope(ShootingProblem& ms, double t, const VectorX& x, double horizon,
                          const ShootingIterate& z, const LqProblem& lq, std::mt19937& rng);

/// The Riccati step of lq reduces the l1 norm of all equalities at the rate its
/// linearisation promises, |c(z (+) e dz)|_1 = (1 - e) |c(z)|_1 + O(e^2), to 1e-4 relative.
void expectViolationRate(ShootingProblem& ms, double t, const VectorX& x, double horizon,
                         const ShootingIterate& z, const LqProblem& lq);

}  // namespace idmpc::test
