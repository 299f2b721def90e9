#include "support/dense_kkt.hpp"

#include <algorithm>

#include <Eigen/LU>

namespace idmpc::test {

// The KKT system of the whole problem in z = [dx_0 .. dx_N, dw_0 .. dw_{N-1}] with the
// constraints dx0 - dx_0, A dx_i + B dw_i + b_i - dx_{i+1} and Dx dx_i + Dw dw_i + d_i, whose
// multipliers are lambda_0, lambda_{i+1} and mu_i (the sign convention of lq_problem.hpp).
LqSolution denseKktSolve(const LqProblem& lq) {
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

}  // namespace idmpc::test
