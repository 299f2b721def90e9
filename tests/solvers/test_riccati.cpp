// The Riccati recursion (solvers/riccati.hpp) against the dense KKT system of the same
// linear-quadratic problem, solved by LU: the increments and every multiplier.

#include <random>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "idmpc/error.hpp"
#include "idmpc/solvers/riccati.hpp"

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

// The KKT system of the whole problem in z = [dx_0 .. dx_N, dw_0 .. dw_{N-1}] with the
// constraints dx0 - dx_0, A dx_i + B dw_i + b_i - dx_{i+1} and Dx dx_i + Dw dw_i + d_i, whose
// multipliers are lambda_0, lambda_{i+1} and mu_i (the sign convention of lq_problem.hpp).
LqSolution denseSolve(const LqProblem& lq) {
  const int N = lq.N(), nx = static_cast<int>(lq.qN.size());
  const int nw = lq.stages[0].nw(), m = lq.stages[0].m();
  const int nz = (N + 1) * nx + N * nw, nc = (N + 1) * nx + N * m;
  MatrixX K = MatrixX::Zero(nz + nc, nz + nc);
  VectorX rhs = VectorX::Zero(nz + nc);
  auto X = [&](int i) { return i * nx; };
  auto W = [&](int i) { return (N + 1) * nx + i * nw; };
  auto Cdyn = [&](int i) { return nz + i * nx; };  // row of constraint lambda_i
  auto Cstage = [&](int i) { return nz + (N + 1) * nx + i * m; };
  auto constraint = [&](int row, int col, const MatrixX& J) {
    K.block(row, col, J.rows(), J.cols()) += J;
    K.block(col, row, J.cols(), J.rows()) += J.transpose();
  };
  for (int i = 0; i < N; ++i) {
    const LqStage& s = lq.stages[static_cast<size_t>(i)];
    K.block(X(i), X(i), nx, nx) += s.Qxx;
    K.block(X(i), W(i), nx, nw) += s.Qxw;
    K.block(W(i), X(i), nw, nx) += s.Qxw.transpose();
    K.block(W(i), W(i), nw, nw) += s.Qww;
    rhs.segment(X(i), nx) = -s.qx;
    rhs.segment(W(i), nw) = -s.qw;
    constraint(Cdyn(i + 1), X(i), s.A);
    constraint(Cdyn(i + 1), W(i), s.B);
    constraint(Cdyn(i + 1), X(i + 1), -MatrixX::Identity(nx, nx));
    rhs.segment(Cdyn(i + 1), nx) = -s.b;
    constraint(Cstage(i), X(i), s.Dx);
    constraint(Cstage(i), W(i), s.Dw);
    rhs.segment(Cstage(i), m) = -s.d;
  }
  K.block(X(N), X(N), nx, nx) += lq.QN;
  rhs.segment(X(N), nx) = -lq.qN;
  constraint(Cdyn(0), X(0), -MatrixX::Identity(nx, nx));
  rhs.segment(Cdyn(0), nx) = -lq.dx0;
  const VectorX z = K.fullPivLu().solve(rhs);
  LqSolution sol(N, nx, nw, m);
  for (int i = 0; i <= N; ++i) {
    sol.dx[static_cast<size_t>(i)] = z.segment(X(i), nx);
    sol.lambda[static_cast<size_t>(i)] = z.segment(Cdyn(i), nx);
  }
  for (int i = 0; i < N; ++i) {
    sol.dw[static_cast<size_t>(i)] = z.segment(W(i), nw);
    sol.mu[static_cast<size_t>(i)] = z.segment(Cstage(i), m);
  }
  return sol;
}

double maxRelativeError(const std::vector<VectorX>& a, const std::vector<VectorX>& b) {
  double scale = 0.0, err = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    scale = std::max(scale, b[i].cwiseAbs().maxCoeff());
    err = std::max(err, (a[i] - b[i]).cwiseAbs().maxCoeff());
  }
  return err / std::max(scale, 1e-300);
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
    const LqSolution ref = denseSolve(lq);
    const std::string name = "N " + std::to_string(c.N) + " nx " + std::to_string(c.nx) +
                             " nw " + std::to_string(c.nw) + " m " + std::to_string(c.m);
    EXPECT_LT(maxRelativeError(sol.dx, ref.dx), 1e-9) << name;
    EXPECT_LT(maxRelativeError(sol.dw, ref.dw), 1e-9) << name;
    EXPECT_LT(maxRelativeError(sol.lambda, ref.lambda), 1e-9) << name;
    if (c.m > 0) {
      EXPECT_LT(maxRelativeError(sol.mu, ref.mu), 1e-9) << name;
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
