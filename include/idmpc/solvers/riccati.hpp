#pragma once

// The Riccati recursion for the linear-quadratic subproblem of a Newton step (LqProblem,
// docs/newton.md, "Riccati recursion"): a backward sweep that eliminates each stage's
// variables and its equality constraints with the value function V_{i+1}(dx) = 1/2 dx^T
// P_{i+1} dx + p_{i+1}^T dx of the stages after it, then a forward sweep from dx_0. O(N) in
// the horizon; per stage one Cholesky factorisation of the stage Hessian (nw) and, with
// constraints, one of their Schur complement (m). Sized once; solving allocates nothing.

#include <memory>
#include <vector>

#include "idmpc/ocp/lq_problem.hpp"

namespace idmpc {

namespace detail {
class RiccatiStage;
}

class RiccatiRecursion {
 public:
  /// For problems of N stages with nx states, nw stage variables and m stage constraints.
  /// Small fixed-base arms (nx = 2 nw <= 12, m <= 1) get stage products of compile-time
  /// sizes unless fixed_sizes is false (for tests: both give the same recursion).
  RiccatiRecursion(int N, int nx, int nw, int m, bool fixed_sizes = true);
  ~RiccatiRecursion();
  RiccatiRecursion(RiccatiRecursion&&) noexcept;
  RiccatiRecursion& operator=(RiccatiRecursion&&) noexcept;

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

  int N_, nx_, nw_, m_;
  std::vector<MatrixX> P_;
  std::vector<VectorX> p_;
  std::vector<Gains> gains_;
  std::unique_ptr<detail::RiccatiStage> kernel_;  // one stage's products and scratch
};

}  // namespace idmpc
