// The Riccati recursion (solvers/riccati.hpp) against the dense KKT system of the same
// linear-quadratic problem, solved by LU: the increments and every multiplier.

#include <random>

#include <gtest/gtest.h>

#include "idmpc/error.hpp"
#include "idmpc/solvers/riccati.hpp"
#include "support/dense_kkt.hpp"

namespace idmpc {
namespace {

MatrixX randomMatrix(int r, int c, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  MatrixX M(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) M(i, j) = n(rng);
  return M;
}

VectorX randomVec(int n, std::mt19937& rng) { return randomMatrix(n, 1, rng); }

// A convex stage: [Qxx Qxw; Qwx Qww] = L L^T + eps I.
LqProblem randomProblem(int N, int nx, int nw, int m, std::mt19937& rng) {
  LqProblem lq(N, nx, nw, m);
  for (LqStage& s : lq.stages) {
    const MatrixX L = randomMatrix(nx + nw, nx + nw, rng);
    const MatrixX H = L * L.transpose() + 0.1 * MatrixX::Identity(nx + nw, nx + nw);
    s.Qxx = H.topLeftCorner(nx, nx);
    s.Qxw = H.topRightCorner(nx, nw);
    s.Qww = H.bottomRightCorner(nw, nw);
    s.qx = randomVec(nx, rng);
    s.qw = randomVec(nw, rng);
    s.A = MatrixX::Identity(nx, nx) + 0.3 * randomMatrix(nx, nx, rng);
    s.B = randomMatrix(nx, nw, rng);
    s.b = randomVec(nx, rng);
    s.Dx = randomMatrix(m, nx, rng);
    s.Dw = randomMatrix(m, nw, rng);
    s.d = randomVec(m, rng);
  }
  const MatrixX L = randomMatrix(nx, nx, rng);
  lq.QN = L * L.transpose();
  lq.qN = randomVec(nx, rng);
  lq.dx0 = randomVec(nx, rng);
  return lq;
}

// A and B of the Euler structure of LqStage::euler_dtau (n = nv), euler_dtau left unset.
void setEulerDynamics(LqProblem& lq, int n, double h, std::mt19937& rng) {
  for (LqStage& s : lq.stages) {
    s.A.setZero();
    s.A.topLeftCorner(n, n) = MatrixX::Identity(n, n) + 0.1 * randomMatrix(n, n, rng);
    s.A.topRightCorner(n, n) = h * (MatrixX::Identity(n, n) + 0.1 * randomMatrix(n, n, rng));
    s.A.bottomRightCorner(n, n).setIdentity();
    s.B.setZero();
    s.B.block(n, 0, n, n).diagonal().setConstant(h);
  }
}

TEST(RiccatiRecursion, EqualsTheDenseKktSolution) {
  struct Case {
    int N, nx, nw, m;
  };
  std::mt19937 rng(1201);
  for (const Case c : {Case{1, 2, 1, 0}, Case{6, 4, 3, 1}, Case{10, 8, 6, 3}, Case{5, 12, 9, 6}}) {
    const LqProblem lq = randomProblem(c.N, c.nx, c.nw, c.m, rng);
    RiccatiRecursion riccati(c.N, c.nx, c.nw, c.m);
    LqSolution sol;
    ASSERT_TRUE(riccati.solve(lq, sol));
    const LqSolution ref = test::denseKktSolve(lq);
    const std::string name = "N " + std::to_string(c.N) + " nx " + std::to_string(c.nx) +
                             " nw " + std::to_string(c.nw) + " m " + std::to_string(c.m);
    EXPECT_LT(test::maxRelativeError(sol.dx, ref.dx), 1e-9) << name;
    EXPECT_LT(test::maxRelativeError(sol.dw, ref.dw), 1e-9) << name;
    EXPECT_LT(test::maxRelativeError(sol.lambda, ref.lambda), 1e-9) << name;
    if (c.m > 0) {
      EXPECT_LT(test::maxRelativeError(sol.mu, ref.mu), 1e-9) << name;
    }
  }
}

// The Euler structure of the multiple-shooting problem (LqStage::euler_dtau): the structured
// products give the dense KKT solution too, and the general path's.
TEST(RiccatiRecursion, EulerStructureEqualsTheGeneralRecursion) {
  std::mt19937 rng(1203);
  const int N = 7, n = 5, nf = 3, m = 4, nx = 2 * n, nw = n + nf;
  const double h = 0.05;
  LqProblem lq = randomProblem(N, nx, nw, m, rng);
  setEulerDynamics(lq, n, h, rng);
  RiccatiRecursion general(N, nx, nw, m), structured(N, nx, nw, m);
  LqSolution a, b;
  ASSERT_TRUE(general.solve(lq, a));
  for (LqStage& s : lq.stages) s.euler_dtau = h;
  ASSERT_TRUE(structured.solve(lq, b));
  const LqSolution ref = test::denseKktSolve(lq);
  EXPECT_LT(test::maxRelativeError(b.dx, ref.dx), 1e-9);
  EXPECT_LT(test::maxRelativeError(b.dw, ref.dw), 1e-9);
  EXPECT_LT(test::maxRelativeError(b.lambda, ref.lambda), 1e-9);
  EXPECT_LT(test::maxRelativeError(b.mu, ref.mu), 1e-9);
  EXPECT_LT(test::maxRelativeError(b.dw, a.dw), 1e-12);
  for (int i = 0; i <= N; ++i) EXPECT_LT((structured.P(i) - general.P(i)).norm(), 1e-10 * (1.0 + general.P(i).norm()));
}

// The stage products of compile-time sizes (arms of nv = 2 .. 4 with one passive joint: nx =
// 2 nv, nw = nv, m = 1) give the dynamic-size recursion, on the general path and the Euler
// one, and the dense KKT solution; the sizes next to them take the dynamic path.
TEST(RiccatiRecursion, FixedSizeStagesEqualTheDynamicOnes) {
  std::mt19937 rng(1204);
  const double h = 0.05;
  for (int n = 1; n <= 5; ++n) {
    for (bool euler : {false, true}) {
      const int N = 6, nx = 2 * n, nw = n, m = 1;
      LqProblem lq = randomProblem(N, nx, nw, m, rng);
      if (euler) {
        setEulerDynamics(lq, n, h, rng);
        for (LqStage& s : lq.stages) s.euler_dtau = h;
      }
      RiccatiRecursion fixed(N, nx, nw, m), dynamic(N, nx, nw, m, false);
      LqSolution a, b;
      ASSERT_TRUE(fixed.solve(lq, a));
      ASSERT_TRUE(dynamic.solve(lq, b));
      const LqSolution ref = test::denseKktSolve(lq);
      const std::string name = "nv " + std::to_string(n) + (euler ? " Euler" : " general");
      EXPECT_LT(test::maxRelativeError(a.dx, ref.dx), 1e-9) << name;
      EXPECT_LT(test::maxRelativeError(a.dw, ref.dw), 1e-9) << name;
      EXPECT_LT(test::maxRelativeError(a.mu, ref.mu), 1e-9) << name;
      EXPECT_LT(test::maxRelativeError(a.dw, b.dw), 1e-12) << name;
      EXPECT_LT(test::maxRelativeError(a.mu, b.mu), 1e-12) << name;
      EXPECT_LT(test::maxRelativeError(a.lambda, b.lambda), 1e-12) << name;
      for (int i = 0; i <= N; ++i) EXPECT_LT((fixed.P(i) - dynamic.P(i)).norm(), 1e-12 * (1.0 + dynamic.P(i).norm())) << name;
    }
  }
}

TEST(RiccatiRecursion, RefusesWhatItCannotSolve) {
  std::mt19937 rng(1202);
  LqProblem lq = randomProblem(3, 4, 3, 1, rng);
  RiccatiRecursion riccati(3, 4, 3, 1);
  LqSolution sol;
  LqProblem wrong = randomProblem(4, 4, 3, 1, rng);
  EXPECT_THROW(riccati.solve(wrong, sol), Error);
  EXPECT_THROW(RiccatiRecursion(3, 4, 2, 3), Error);  // more constraints than variables
  lq.stages[1].Qww = -MatrixX::Identity(3, 3) * 100.0;  // not convex
  EXPECT_FALSE(riccati.solve(lq, sol));
  lq = randomProblem(3, 4, 3, 1, rng);
  lq.stages[2].Dw.setZero();  // the constraint does not involve the stage's variables
  EXPECT_FALSE(riccati.solve(lq, sol));
}

}  // namespace
}  // namespace idmpc
