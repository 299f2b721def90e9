#pragma once

// The linear-quadratic subproblem of one Newton step of the multiple-shooting problem
// (docs/newton.md): what the problem's linearisation gives and a Riccati recursion solves.
//
//   min  sum_i 1/2 [dx_i; dw_i]^T [Qxx Qxw; Qxw^T Qww] [dx_i; dw_i] + qx^T dx_i + qw^T dw_i
//        + 1/2 dx_N^T Q_N dx_N + q_N^T dx_N
//   s.t. dx_0 = dx0,
//        dx_{i+1} = A_i dx_i + B_i dw_i + b_i,     (multiplier lambda_{i+1})
//        Dx_i dx_i + Dw_i dw_i + d_i = 0,          (multiplier mu_i)
//
// dx_i is the state increment in tangent coordinates (nx = 2 nv), dw_i the stage's own
// variables (for the inverse-dynamics formulation a_i and f_i). Every stage has the same
// sizes, fixed at setup, so that nothing is reallocated when the contacts change.

#include <vector>

#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

struct LqStage {
  MatrixX Qxx, Qxw, Qww;
  VectorX qx, qw;
  MatrixX A, B;
  VectorX b;
  MatrixX Dx, Dw;
  VectorX d;
  /// When positive, A and B have the structure of the Euler state equation of
  /// docs/newton.md with dx = [dq; dv] (nv each) and dw = [da; ...]:
  ///   A = [Fq Fv; 0 I],   B = [0 0; dtau I 0],   dtau = euler_dtau,
  /// which the Riccati recursion exploits (A and B must hold exactly that). 0: general.
  double euler_dtau = 0.0;

  LqStage() = default;
  /// Zero-filled blocks for nx states, nw stage variables and m stage constraints.
  LqStage(int nx, int nw, int m)
      : Qxx(MatrixX::Zero(nx, nx)),
        Qxw(MatrixX::Zero(nx, nw)),
        Qww(MatrixX::Zero(nw, nw)),
        qx(VectorX::Zero(nx)),
        qw(VectorX::Zero(nw)),
        A(MatrixX::Zero(nx, nx)),
        B(MatrixX::Zero(nx, nw)),
        b(VectorX::Zero(nx)),
        Dx(MatrixX::Zero(m, nx)),
        Dw(MatrixX::Zero(m, nw)),
        d(VectorX::Zero(m)) {}
  int nx() const { return static_cast<int>(qx.size()); }
  int nw() const { return static_cast<int>(qw.size()); }
  int m() const { return static_cast<int>(d.size()); }
};

struct LqProblem {
  std::vector<LqStage> stages;
  MatrixX QN;
  VectorX qN;
  VectorX dx0;

  LqProblem() = default;
  LqProblem(int N, int nx, int nw, int m)
      : stages(static_cast<size_t>(N), LqStage(nx, nw, m)),
        QN(MatrixX::Zero(nx, nx)),
        qN(VectorX::Zero(nx)),
        dx0(VectorX::Zero(nx)) {}
  int N() const { return static_cast<int>(stages.size()); }
};

/// The solution of an LqProblem: the increments and the multipliers (lambda_0 belongs to the
/// initial condition).
struct LqSolution {
  std::vector<VectorX> dx, lambda;  // N + 1 each
  std::vector<VectorX> dw, mu;      // N each

  LqSolution() = default;
  LqSolution(int N, int nx, int nw, int m)
      : dx(static_cast<size_t>(N + 1), VectorX::Zero(nx)),
        lambda(static_cast<size_t>(N + 1), VectorX::Zero(nx)),
        dw(static_cast<size_t>(N), VectorX::Zero(nw)),
        mu(static_cast<size_t>(N), VectorX::Zero(m)) {}
};

}  // namespace idmpc
