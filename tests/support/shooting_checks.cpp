#include "support/shooting_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "idmpc/solvers/riccati.hpp"
#include "support/dense_kkt.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {

void expectRiccatiEqualsDenseKkt(const ShootingProblem& ms, const LqProblem& lq) {
  RiccatiRecursion riccati(ms.N(), ms.nx(), ms.nw(), ms.m());
  LqSolution sol;
  ASSERT_TRUE(riccati.solve(lq, sol));
  const LqSolution ref = denseKktSolve(lq);
  EXPECT_LT(maxRelativeError(sol.dx, ref.dx), 1e-9);
  EXPECT_LT(maxRelativeError(sol.dw, ref.dw), 1e-9);
  EXPECT_LT(maxRelativeError(sol.lambda, ref.lambda), 1e-9);
  if (ms.m() > 0) {
    EXPECT_LT(maxRelativeError(sol.mu, ref.mu), 1e-9);
  }
}

void expectObjectiveSlope(ShootingProblem& ms, double t, const VectorX& x, double horizon,
                          const ShootingIterate& z, const LqProblem& lq, std::mt19937& rng) {
  LqSolution dir(ms.N(), ms.nx(), ms.nw(), ms.m());
  double slope = 0.0;
  for (int i = 0; i <= ms.N(); ++i) {
    dir.dx[i] = randomVector(ms.nx(), rng);
    slope += (i < ms.N() ? lq.stages[i].qx : lq.qN).dot(dir.dx[i]);
    if (i == ms.N()) break;
    dir.dw[i] = randomVector(ms.nw(), rng);
    slope += lq.stages[i].qw.dot(dir.dw[i]);
  }
  const double eps = 1e-6;
  ShootingIterate zp = z, zm = z;
  ms.retract(z, dir, eps, zp);
  ms.retract(z, dir, -eps, zm);
  const double fd = (ms.evaluate(t, x, horizon, zp).cost - ms.evaluate(t, x, horizon, zm).cost) / (2 * eps);
  EXPECT_NEAR(fd, slope, 1e-6 * (1.0 + std::abs(slope))) << "objective";
}

void expectViolationRate(ShootingProblem& ms, double t, const VectorX& x, double horizon,
                         const ShootingIterate& z, const LqProblem& lq) {
  RiccatiRecursion riccati(ms.N(), ms.nx(), ms.nw(), ms.m());
  LqSolution step;
  ASSERT_TRUE(riccati.solve(lq, step));
  const double violation = ms.evaluate(t, x, horizon, z).violation, alpha = 1e-6;
  ShootingIterate zp = z;
  ms.retract(z, step, alpha, zp);
  const double rate = (violation - ms.evaluate(t, x, horizon, zp).violation) / alpha;
  EXPECT_NEAR(rate, violation, 1e-4 * violation) << "equalities";
}

}  // namespace idmpc::test
