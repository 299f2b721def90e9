// The Riccati recursion of docs/newton.md ("Riccati recursion"). With V_{i+1}(dx) =
// 1/2 dx^T P dx + p^T dx, stage i's variables minimise
//   1/2 [dx; dw]^T F [dx; dw] + f^T [dx; dw]  s.t.  Dx dx + Dw dw + d = 0,
//   F = [Qxx + A^T P A, Qxw + A^T P B; ., Qww + B^T P B],  f = [qx; qw] + [A B]^T (P b + p),
// whose conditions Fww dw + Fxw^T dx + fw + Dw^T mu = 0, Dw dw = -(Dx dx + d) give, with
// G = Fww^-1 Fxw^T, g = Fww^-1 fw, Y = Fww^-1 Dw^T and S = Dw Y,
//   mu = S^-1 (Dx - Dw G) dx + S^-1 (d - Dw g),   dw = -(G + Y Kmu) dx - (g + Y kmu),
// and V_i's gradient Fxx dx + Fxw dw + fx + Dx^T mu (the constraint's term because Dw K = -Dx).
// With Fww = L L^T, S = Ls Ls^T, Ghat = L^-1 Fxw^T, Yhat = L^-1 Dw^T (so S = Yhat^T Yhat)
// and Rhat = Ls^-1 (Dx - Yhat^T Ghat), the Hessian of V_i is the symmetric
//   P = Fxx - Ghat^T Ghat + Rhat^T Rhat,
// and p = fx - Ghat^T ghat + Rhat^T rhat likewise.

#include "idmpc/solvers/riccati.hpp"

#include <algorithm>

#include "idmpc/error.hpp"

namespace idmpc {

// The factorisations are constructed with their sizes, never assigned: Eigen's LLT(size)
// leaves its status unset, and copying an unset status is undefined behaviour (UBSan).
RiccatiRecursion::RiccatiRecursion(int N, int nx, int nw, int m)
    : N_(N), nx_(nx), nw_(nw), m_(m), llt_w_(std::max(nw, 0)), llt_s_(std::max(m, 0)) {
  if (N < 1 || nx < 1 || nw < 0 || m < 0 || m > nw) {
    fail("RiccatiRecursion: need N >= 1, nx >= 1 and 0 <= m <= nw (N = ", N, ", nx = ", nx,
         ", nw = ", nw, ", m = ", m, ")");
  }
  P_.assign(static_cast<size_t>(N + 1), MatrixX::Zero(nx, nx));
  p_.assign(static_cast<size_t>(N + 1), VectorX::Zero(nx));
  gains_.assign(static_cast<size_t>(N),
                Gains{MatrixX::Zero(nw, nx), MatrixX::Zero(m, nx), VectorX::Zero(nw), VectorX::Zero(m)});
  Linv_.resize(nw, nw);
  Ghat_.resize(nw, nx);
  ghat_.resize(nw);
  Yhat_.resize(nw, m);
  LSinv_.resize(m, m);
  Rhat_.resize(m, nx);
  rhat_.resize(m);
  PA_.resize(nx, nx);
  PB_.resize(nx, nw);
  Fxx_.resize(nx, nx);
  Fxw_.resize(nx, nw);
  Fww_.resize(nw, nw);
  S_.resize(m, m);
  R_.resize(m, nx);
  Pbp_.resize(nx);
  fx_.resize(nx);
  fw_.resize(nw);
  r_.resize(m);
}

// F and f of the file comment for a general stage.
void RiccatiRecursion::generalTerms(const LqStage& s, const MatrixX& P_next, const VectorX& p_next) {
  PA_.noalias() = P_next * s.A;
  PB_.noalias() = P_next * s.B;
  Pbp_ = p_next;
  Pbp_.noalias() += P_next * s.b;
  Fxx_ = s.Qxx;
  Fxx_.noalias() += s.A.transpose() * PA_;
  Fxw_ = s.Qxw;
  Fxw_.noalias() += s.A.transpose() * PB_;
  Fww_ = s.Qww;
  Fww_.noalias() += s.B.transpose() * PB_;
  fx_ = s.qx;
  fx_.noalias() += s.A.transpose() * Pbp_;
  fw_ = s.qw;
  fw_.noalias() += s.B.transpose() * Pbp_;
}

// The same for the Euler structure of LqStage::euler_dtau, A = [Fq Fv; 0 I] and
// B = [0 0; h I 0] (n = nv): with P = [Pqq Pqv; Pvq Pvv],
//   P A = [Pqq Fq, Pqq Fv + Pqv; Pvq Fq, Pvq Fv + Pvv],  A^T X = [Fq^T X_q; Fv^T X_q + X_v],
//   P B = h [Pqv; Pvv] in the a columns, B^T P B = h^2 Pvv on the a block,
// about a third of the general products.
void RiccatiRecursion::eulerTerms(const LqStage& s, const MatrixX& P_next, const VectorX& p_next) {
  const int n = nx_ / 2;
  const double h = s.euler_dtau;
  const auto Fq = s.A.topLeftCorner(n, n);
  const auto Fv = s.A.topRightCorner(n, n);
  const auto Pq = P_next.topRows(n);     // [Pqq Pqv]
  const auto Pv = P_next.bottomRows(n);  // [Pvq Pvv]
  // X = P A, then Fxx = Qxx + A^T X.
  PA_.leftCols(n).noalias() = P_next.leftCols(n) * Fq;
  PA_.rightCols(n) = P_next.rightCols(n);
  PA_.rightCols(n).noalias() += P_next.leftCols(n) * Fv;
  Fxx_ = s.Qxx;
  Fxx_.topRows(n).noalias() += Fq.transpose() * PA_.topRows(n);
  Fxx_.bottomRows(n).noalias() += Fv.transpose() * PA_.topRows(n);
  Fxx_.bottomRows(n) += PA_.bottomRows(n);
  // Fxw = Qxw + A^T P B: only the a columns of B are non-zero.
  Fxw_ = s.Qxw;
  auto Fxa = Fxw_.leftCols(n);
  Fxa.topRows(n).noalias() += h * (Fq.transpose() * Pq.rightCols(n));
  Fxa.bottomRows(n).noalias() += h * (Fv.transpose() * Pq.rightCols(n));
  Fxa.bottomRows(n) += h * Pv.rightCols(n);
  Fww_ = s.Qww;
  Fww_.topLeftCorner(n, n) += (h * h) * P_next.bottomRightCorner(n, n);
  Pbp_ = p_next;
  Pbp_.noalias() += P_next * s.b;
  fx_ = s.qx;
  fx_.head(n).noalias() += Fq.transpose() * Pbp_.head(n);
  fx_.tail(n).noalias() += Fv.transpose() * Pbp_.head(n);
  fx_.tail(n) += Pbp_.tail(n);
  fw_ = s.qw;
  fw_.head(n) += h * Pbp_.tail(n);
}

bool RiccatiRecursion::stage(const LqStage& s, const MatrixX& P_next, const VectorX& p_next,
                             Gains& gains, MatrixX& P, VectorX& p) {
  if (s.euler_dtau > 0.0) {
    eulerTerms(s, P_next, p_next);
  } else {
    generalTerms(s, P_next, p_next);
  }
  llt_w_.compute(Fww_);
  if (llt_w_.info() != Eigen::Success && !augment(s)) return false;
  // Products with the inverse Cholesky factors (small dense triangular inverses, then matrix
  // products; faster here than triangular solves with many right-hand sides).
  Linv_.setIdentity();
  llt_w_.matrixL().solveInPlace(Linv_);
  Ghat_.noalias() = Linv_ * Fxw_.transpose();
  ghat_.noalias() = Linv_ * fw_;
  P = Fxx_;
  P.noalias() -= Ghat_.transpose() * Ghat_;
  p = fx_;
  p.noalias() -= Ghat_.transpose() * ghat_;
  if (m_ > 0) {
    Yhat_.noalias() = Linv_ * s.Dw.transpose();
    S_.noalias() = Yhat_.transpose() * Yhat_;
    llt_s_.compute(S_);
    if (llt_s_.info() != Eigen::Success) return false;
    LSinv_.setIdentity();
    llt_s_.matrixL().solveInPlace(LSinv_);
    R_ = s.Dx;
    R_.noalias() -= Yhat_.transpose() * Ghat_;
    r_ = s.d;
    r_.noalias() -= Yhat_.transpose() * ghat_;
    Rhat_.noalias() = LSinv_ * R_;
    rhat_.noalias() = LSinv_ * r_;
    P.noalias() += Rhat_.transpose() * Rhat_;
    p.noalias() += Rhat_.transpose() * rhat_;
    gains.Kmu.noalias() = LSinv_.transpose() * Rhat_;
    gains.kmu.noalias() = LSinv_.transpose() * rhat_;
    Ghat_.noalias() += Yhat_ * gains.Kmu;
    ghat_.noalias() += Yhat_ * gains.kmu;
  }
  gains.K.noalias() = -Linv_.transpose() * Ghat_;
  gains.k.noalias() = -Linv_.transpose() * ghat_;
  return P.allFinite() && p.allFinite();
}

// When Fww is positive definite only on the null space of Dw (an exact Hessian's negative
// curvature, which the constraints remove), the stage is solved with F + rho [Dx Dw]^T
// [Dx Dw] and f + rho [Dx Dw]^T d: the same dw and mu, and the same V_i, since the added
// 1/2 rho |Dx dx + Dw dw + d|^2 vanishes on the constraint.
bool RiccatiRecursion::augment(const LqStage& s) {
  if (m_ == 0) return false;
  const double scale = Fww_.cwiseAbs().maxCoeff(), dscale = s.Dw.cwiseAbs2().rowwise().sum().maxCoeff();
  if (!(dscale > 0.0)) return false;
  for (double rho = 1e2 * (1.0 + scale) / dscale; rho < 1e12 * (1.0 + scale) / dscale; rho *= 1e2) {
    Fww_.noalias() += rho * s.Dw.transpose() * s.Dw;
    Fxw_.noalias() += rho * s.Dx.transpose() * s.Dw;
    Fxx_.noalias() += rho * s.Dx.transpose() * s.Dx;
    fw_.noalias() += rho * s.Dw.transpose() * s.d;
    fx_.noalias() += rho * s.Dx.transpose() * s.d;
    llt_w_.compute(Fww_);
    if (llt_w_.info() == Eigen::Success) return true;
  }
  return false;
}

bool RiccatiRecursion::backward(const LqProblem& lq) {
  if (lq.N() != N_ || lq.QN.rows() != nx_ || lq.QN.cols() != nx_ || lq.qN.size() != nx_ ||
      lq.dx0.size() != nx_) {
    fail("RiccatiRecursion: the LqProblem has N = ", lq.N(), ", nx = ", lq.qN.size(),
         "; the recursion was sized for N = ", N_, ", nx = ", nx_);
  }
  for (const LqStage& s : lq.stages) {
    if (s.nx() != nx_ || s.nw() != nw_ || s.m() != m_) {
      fail("RiccatiRecursion: a stage has nx = ", s.nx(), ", nw = ", s.nw(), ", m = ", s.m(),
           "; the recursion was sized for ", nx_, ", ", nw_, ", ", m_);
    }
  }
  P_[static_cast<size_t>(N_)] = lq.QN;
  p_[static_cast<size_t>(N_)] = lq.qN;
  for (int i = N_ - 1; i >= 0; --i) {
    const size_t k = static_cast<size_t>(i);
    if (!stage(lq.stages[k], P_[k + 1], p_[k + 1], gains_[k], P_[k], p_[k])) return false;
  }
  return true;
}

void RiccatiRecursion::forward(const LqProblem& lq, LqSolution& sol) const {
  sol.dx.resize(static_cast<size_t>(N_ + 1));
  sol.lambda.resize(static_cast<size_t>(N_ + 1));
  sol.dw.resize(static_cast<size_t>(N_));
  sol.mu.resize(static_cast<size_t>(N_));
  sol.dx[0] = lq.dx0;
  for (int i = 0; i < N_; ++i) {
    const size_t k = static_cast<size_t>(i);
    const LqStage& s = lq.stages[k];
    const Gains& gk = gains_[k];
    const VectorX& dx = sol.dx[k];
    sol.dw[k] = gk.k;
    sol.dw[k].noalias() += gk.K * dx;
    sol.mu[k] = gk.kmu;
    sol.mu[k].noalias() += gk.Kmu * dx;
    sol.lambda[k] = p_[k];
    sol.lambda[k].noalias() += P_[k] * dx;
    sol.dx[k + 1] = s.b;
    sol.dx[k + 1].noalias() += s.A * dx;
    sol.dx[k + 1].noalias() += s.B * sol.dw[k];
  }
  const size_t n = static_cast<size_t>(N_);
  sol.lambda[n] = p_[n];
  sol.lambda[n].noalias() += P_[n] * sol.dx[n];
}

}  // namespace idmpc
