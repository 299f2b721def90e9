// The Riccati recursion of docs/newton.md ("Riccati recursion"). With V_{i+1}(dx) =
// 1/2 dx^T P dx + p^T dx, stage i's variables minimise
//   1/2 [dx; dw]^T F [dx; dw] + f^T [dx; dw]  s.t.  Dx dx + Dw dw + d = 0,
//   F = [Qxx + A^T P A, Qxw + A^T P B; ., Qww + B^T P B],  f = [qx; qw] + [A B]^T (P b + p),
// whose conditions Fww dw + Fxw^T dx + fw + Dw^T mu = 0, Dw dw = -(Dx dx + d) give, with
// G = Fww^-1 Fxw^T, g = Fww^-1 fw, Y = Fww^-1 Dw^T and S = Dw Y,
//   mu = S^-1 (Dx - Dw G) dx + S^-1 (d - Dw g),   dw = -(G + Y Kmu) dx - (g + Y kmu),
// and V_i's gradient Fxx dx + Fxw dw + fx + Dx^T mu (the constraint's term because Dw K = -Dx).

#include "idmpc/solvers/riccati.hpp"

#include "idmpc/error.hpp"

namespace idmpc {

RiccatiRecursion::RiccatiRecursion(int N, int nx, int nw, int m)
    : N_(N), nx_(nx), nw_(nw), m_(m) {
  if (N < 1 || nx < 1 || nw < 0 || m < 0 || m > nw) {
    fail("RiccatiRecursion: need N >= 1, nx >= 1 and 0 <= m <= nw (N = ", N, ", nx = ", nx,
         ", nw = ", nw, ", m = ", m, ")");
  }
  P_.assign(static_cast<size_t>(N + 1), MatrixX::Zero(nx, nx));
  p_.assign(static_cast<size_t>(N + 1), VectorX::Zero(nx));
  gains_.assign(static_cast<size_t>(N),
                Gains{MatrixX::Zero(nw, nx), MatrixX::Zero(m, nx), VectorX::Zero(nw), VectorX::Zero(m)});
  PA_.resize(nx, nx);
  PB_.resize(nx, nw);
  Fxx_.resize(nx, nx);
  Fxw_.resize(nx, nw);
  Fww_.resize(nw, nw);
  G_.resize(nw, nx);
  Y_.resize(nw, m);
  S_.resize(m, m);
  R_.resize(m, nx);
  Pbp_.resize(nx);
  fx_.resize(nx);
  fw_.resize(nw);
  g_.resize(nw);
  r_.resize(m);
  llt_w_ = Eigen::LLT<MatrixX>(nw);
  llt_s_ = Eigen::LLT<MatrixX>(m);
}

bool RiccatiRecursion::stage(const LqStage& s, const MatrixX& P_next, const VectorX& p_next,
                             Gains& gains, MatrixX& P, VectorX& p) {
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

  G_ = Fxw_.transpose();
  g_ = fw_;
  llt_w_.compute(Fww_);
  if (llt_w_.info() != Eigen::Success && !augment(s)) return false;
  llt_w_.solveInPlace(G_);
  llt_w_.solveInPlace(g_);
  gains.K.noalias() = -G_;
  gains.k.noalias() = -g_;
  if (m_ > 0) {
    Y_ = s.Dw.transpose();
    llt_w_.solveInPlace(Y_);
    S_.noalias() = s.Dw * Y_;
    llt_s_.compute(S_);
    if (llt_s_.info() != Eigen::Success) return false;
    gains.Kmu = s.Dx;
    gains.Kmu.noalias() -= s.Dw * G_;
    llt_s_.solveInPlace(gains.Kmu);
    gains.kmu = s.d;
    gains.kmu.noalias() -= s.Dw * g_;
    llt_s_.solveInPlace(gains.kmu);
    gains.K.noalias() -= Y_ * gains.Kmu;
    gains.k.noalias() -= Y_ * gains.kmu;
  }
  P = Fxx_;
  P.noalias() += Fxw_ * gains.K;
  p = fx_;
  p.noalias() += Fxw_ * gains.k;
  if (m_ > 0) {
    P.noalias() += s.Dx.transpose() * gains.Kmu;
    p.noalias() += s.Dx.transpose() * gains.kmu;
  }
  // P is symmetric in exact arithmetic (the Hessian of V_i); keep it so.
  PA_ = P.transpose();
  P += PA_;
  P *= 0.5;
  return P.allFinite() && p.allFinite();
}

// When Fww is positive definite only on the null space of Dw (an exact Hessian's negative
// curvature, which the constraints remove), the stage's conditions are solved with
// Fww + rho Dw^T Dw, and Fxw^T, fw moved by rho Dw^T Dx, rho Dw^T d: the same dw and mu,
// since rho Dw^T (Dw dw + Dx dx + d) = 0 on the solution. V_i keeps the unmodified terms.
bool RiccatiRecursion::augment(const LqStage& s) {
  if (m_ == 0) return false;
  const double scale = Fww_.cwiseAbs().maxCoeff(), dscale = s.Dw.cwiseAbs2().rowwise().sum().maxCoeff();
  if (!(dscale > 0.0)) return false;
  for (double rho = 1e2 * (1.0 + scale) / dscale; rho < 1e12 * (1.0 + scale) / dscale; rho *= 1e2) {
    Fww_.noalias() += rho * s.Dw.transpose() * s.Dw;
    G_.noalias() += rho * s.Dw.transpose() * s.Dx;
    g_.noalias() += rho * s.Dw.transpose() * s.d;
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
