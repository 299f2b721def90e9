#pragma once

// The Riccati recursion for the linear-quadratic subproblem of a Newton step (LqProblem,
// docs/newton.md, "Riccati recursion"): a backward sweep that eliminates each stage's
// variables and its equality constraints with the value function V_{i+1}(dx) = 1/2 dx^T
// P_{i+1} dx + p_{i+1}^T dx of the stages after it, then a forward sweep from dx_0. O(N) in
// the horizon; per stage one Cholesky factorisation of the stage Hessian (nw) and, with
// constraints, one of their Schur complement (m). Sized once; solving allocates nothing.

#include <vector>

#include <Eigen/Cholesky>

#include "idmpc/ocp/lq_problem.hpp"

namespace idmpc {

class RiccatiRecursion {
 public:
  /// For problems of N stages with nx states, nw stage variables and m stage constraints.
  RiccatiRecursion(int N, int nx, int nw, int m);

  /// The backward sweep. Returns false when a stage's Hessian Qww + B^T P B is not positive
  /// definite on the null space of its constraints Dw, or Dw has not full row rank (the step
  /// is then not defined; the caller regularises or gives up). Throws idmpc::Error for an LqProblem of other sizes.
  bool backward(const LqProblem& lq);
  /// The forward sweep after a successful backward(): the increments and the multipliers.
  void forward(const LqProblem& lq, LqSolution& sol) const;
  /// Both sweeps.
  bool solve(const LqProblem& lq, LqSolution& sol) {
    if (!backward(lq)) return false;
    forward(lq, sol);
    return true;
  }

  /// The value function's Hessian P_i and gradient p_i (i = 0 .. N) of the last backward().
  const MatrixX& P(int i) const { return P_[static_cast<size_t>(i)]; }
  const VectorX& p(int i) const { return p_[static_cast<size_t>(i)]; }

 private:
  struct Gains {
    MatrixX K, Kmu;  // dw = K dx + k, mu = Kmu dx + kmu
    VectorX k, kmu;
  };
  bool augment(const LqStage& s);
  void generalTerms(const LqStage& s, const MatrixX& P_next, const VectorX& p_next);
  void eulerTerms(const LqStage& s, const MatrixX& P_next, const VectorX& p_next);
  bool stage(const LqStage& s, const MatrixX& P_next, const VectorX& p_next, Gains& gains,
             MatrixX& P, VectorX& p);

  int N_, nx_, nw_, m_;
  std::vector<MatrixX> P_;
  std::vector<VectorX> p_;
  std::vector<Gains> gains_;
  // Scratch of one stage.
  MatrixX PA_, PB_, Fxx_, Fxw_, Fww_, S_, R_, Linv_, Ghat_, Yhat_, LSinv_, Rhat_;
  VectorX Pbp_, fx_, fw_, r_, ghat_, rhat_;
  Eigen::LLT<MatrixX> llt_w_, llt_s_;
};

}  // namespace idmpc
