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
//
// One stage is a template on its sizes (StageKernel<NX, NW, M>): Dynamic for any problem,
// and compile-time sizes for the small arms of armKernel, whose 8 x 8 and 4 x 4 blocks
// Eigen's dynamic-size kernels handle several times slower than the arithmetic (the
// swing-up's backward sweep: 60 -> 16 us; docs/newton.md, "Riccati recursion").

#include "idmpc/solvers/riccati.hpp"

#include <algorithm>
#include <memory>

#include "idmpc/error.hpp"

namespace idmpc {

namespace detail {

// One stage of the backward sweep.
class RiccatiStage {
 public:
  virtual ~RiccatiStage() = default;
  /// Stage s with V_{i+1} = (P_next, p_next): V_i into (P, p) and the gains; false where
  /// RiccatiRecursion::backward() fails.
  virtual bool stage(const LqStage& s, const MatrixX& P_next, const VectorX& p_next, MatrixX& K, VectorX& k,
                     MatrixX& Kmu, VectorX& kmu, MatrixX& P, VectorX& p) = 0;
};

}  // namespace detail

namespace {

template <int R, int C>
using Mat = Eigen::Matrix<double, R, C>;
template <int R>
using Vec = Eigen::Matrix<double, R, 1>;
template <int R, int C>
using MapMat = Eigen::Map<Mat<R, C>>;
template <int R, int C>
using ConstMapMat = Eigen::Map<const Mat<R, C>>;
template <int R>
using ConstMapVec = Eigen::Map<const Vec<R>>;
template <int R>
using MapVec = Eigen::Map<Vec<R>>;

constexpr int half(int n) { return n == Eigen::Dynamic ? Eigen::Dynamic : n / 2; }

// One stage's scratch and products for nx = NX, nw = NW, m = M (each possibly Dynamic). The
// data of LqStage, P and the gains are dynamic matrices, read and written through maps of
// these sizes.
template <int NX, int NW, int M>
class StageKernel final : public detail::RiccatiStage {
 public:
  static constexpr int NV = half(NX);

  // The factorisations are constructed with their sizes, never assigned: Eigen's LLT(size)
  // leaves its status unset, and copying an unset status is undefined behaviour (UBSan).
  StageKernel(int nx, int nw, int m)
      : nx_(nx), nw_(nw), m_(m), PA_(nx, nx), PB_(nx, nw), Fxx_(nx, nx), Fxw_(nx, nw), Fww_(nw, nw),
        S_(m, m), R_(m, nx), Linv_(nw, nw), Ghat_(nw, nx), Yhat_(nw, m), LSinv_(m, m), Rhat_(m, nx),
        Pbp_(nx), fx_(nx), fw_(nw), r_(m), ghat_(nw), rhat_(m), llt_w_(nw), llt_s_(m) {}

  bool stage(const LqStage& s, const MatrixX& P_next_in, const VectorX& p_next_in, MatrixX& K_out,
             VectorX& k_out, MatrixX& Kmu_out, VectorX& kmu_out, MatrixX& P_out, VectorX& p_out) override {
    const int nx = nx_, nw = nw_, m = m_;
    const ConstMapMat<NX, NX> P_next(P_next_in.data(), nx, nx);
    const ConstMapVec<NX> p_next(p_next_in.data(), nx);
    if (s.euler_dtau > 0.0) {
      eulerTerms(s, P_next, p_next);
    } else {
      generalTerms(s, P_next, p_next);
    }
    llt_w_.compute(Fww_);
    if (llt_w_.info() != Eigen::Success && !augment(s)) return false;
    MapMat<NX, NX> P(P_out.data(), nx, nx);
    MapVec<NX> p(p_out.data(), nx);
    MapMat<NW, NX> K(K_out.data(), nw, nx);
    MapVec<NW> k(k_out.data(), nw);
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
    if (m > 0) {
      const ConstMapMat<M, NX> Dx(s.Dx.data(), m, nx);
      const ConstMapMat<M, NW> Dw(s.Dw.data(), m, nw);
      const ConstMapVec<M> d(s.d.data(), m);
      MapMat<M, NX> Kmu(Kmu_out.data(), m, nx);
      MapVec<M> kmu(kmu_out.data(), m);
      Yhat_.noalias() = Linv_ * Dw.transpose();
      S_.noalias() = Yhat_.transpose() * Yhat_;
      llt_s_.compute(S_);
      if (llt_s_.info() != Eigen::Success) return false;
      LSinv_.setIdentity();
      llt_s_.matrixL().solveInPlace(LSinv_);
      R_ = Dx;
      R_.noalias() -= Yhat_.transpose() * Ghat_;
      r_ = d;
      r_.noalias() -= Yhat_.transpose() * ghat_;
      Rhat_.noalias() = LSinv_ * R_;
      rhat_.noalias() = LSinv_ * r_;
      P.noalias() += Rhat_.transpose() * Rhat_;
      p.noalias() += Rhat_.transpose() * rhat_;
      Kmu.noalias() = LSinv_.transpose() * Rhat_;
      kmu.noalias() = LSinv_.transpose() * rhat_;
      Ghat_.noalias() += Yhat_ * Kmu;
      ghat_.noalias() += Yhat_ * kmu;
    }
    K.noalias() = -Linv_.transpose() * Ghat_;
    k.noalias() = -Linv_.transpose() * ghat_;
    return P.allFinite() && p.allFinite();
  }

 private:
  // F and f of the file comment for a general stage.
  void generalTerms(const LqStage& s, const ConstMapMat<NX, NX>& P_next, const ConstMapVec<NX>& p_next) {
    const int nx = nx_, nw = nw_;
    const ConstMapMat<NX, NX> A(s.A.data(), nx, nx);
    const ConstMapMat<NX, NW> B(s.B.data(), nx, nw);
    PA_.noalias() = P_next * A;
    PB_.noalias() = P_next * B;
    Pbp_ = p_next;
    Pbp_.noalias() += P_next * ConstMapVec<NX>(s.b.data(), nx);
    Fxx_ = ConstMapMat<NX, NX>(s.Qxx.data(), nx, nx);
    Fxx_.noalias() += A.transpose() * PA_;
    Fxw_ = ConstMapMat<NX, NW>(s.Qxw.data(), nx, nw);
    Fxw_.noalias() += A.transpose() * PB_;
    Fww_ = ConstMapMat<NW, NW>(s.Qww.data(), nw, nw);
    Fww_.noalias() += B.transpose() * PB_;
    fx_ = ConstMapVec<NX>(s.qx.data(), nx);
    fx_.noalias() += A.transpose() * Pbp_;
    fw_ = ConstMapVec<NW>(s.qw.data(), nw);
    fw_.noalias() += B.transpose() * Pbp_;
  }

  // The same for the Euler structure of LqStage::euler_dtau, A = [Fq Fv; 0 I] and
  // B = [0 0; h I 0] (n = nv): with P = [Pqq Pqv; Pvq Pvv],
  //   P A = [Pqq Fq, Pqq Fv + Pqv; Pvq Fq, Pvq Fv + Pvv],  A^T X = [Fq^T X_q; Fv^T X_q + X_v],
  //   P B = h [Pqv; Pvv] in the a columns, B^T P B = h^2 Pvv on the a block,
  // about a third of the general products.
  void eulerTerms(const LqStage& s, const ConstMapMat<NX, NX>& P_next, const ConstMapVec<NX>& p_next) {
    const int n = nx_ / 2, nx = nx_, nw = nw_;
    const double h = s.euler_dtau;
    const ConstMapMat<NX, NX> A(s.A.data(), nx, nx);
    const auto Fq = A.template topLeftCorner<NV, NV>(n, n);
    const auto Fv = A.template topRightCorner<NV, NV>(n, n);
    const auto Pq = P_next.template topRows<NV>(n);     // [Pqq Pqv]
    const auto Pv = P_next.template bottomRows<NV>(n);  // [Pvq Pvv]
    // X = P A, then Fxx = Qxx + A^T X.
    PA_.template leftCols<NV>(n).noalias() = P_next.template leftCols<NV>(n) * Fq;
    PA_.template rightCols<NV>(n) = P_next.template rightCols<NV>(n);
    PA_.template rightCols<NV>(n).noalias() += P_next.template leftCols<NV>(n) * Fv;
    Fxx_ = ConstMapMat<NX, NX>(s.Qxx.data(), nx, nx);
    Fxx_.template topRows<NV>(n).noalias() += Fq.transpose() * PA_.template topRows<NV>(n);
    Fxx_.template bottomRows<NV>(n).noalias() += Fv.transpose() * PA_.template topRows<NV>(n);
    Fxx_.template bottomRows<NV>(n) += PA_.template bottomRows<NV>(n);
    // Fxw = Qxw + A^T P B: only the a columns of B are non-zero.
    Fxw_ = ConstMapMat<NX, NW>(s.Qxw.data(), nx, nw);
    auto Fxa = Fxw_.template leftCols<NV>(n);
    Fxa.template topRows<NV>(n).noalias() += h * (Fq.transpose() * Pq.template rightCols<NV>(n));
    Fxa.template bottomRows<NV>(n).noalias() += h * (Fv.transpose() * Pq.template rightCols<NV>(n));
    Fxa.template bottomRows<NV>(n) += h * Pv.template rightCols<NV>(n);
    Fww_ = ConstMapMat<NW, NW>(s.Qww.data(), nw, nw);
    Fww_.template topLeftCorner<NV, NV>(n, n) += (h * h) * P_next.template bottomRightCorner<NV, NV>(n, n);
    Pbp_ = p_next;
    Pbp_.noalias() += P_next * ConstMapVec<NX>(s.b.data(), nx);
    fx_ = ConstMapVec<NX>(s.qx.data(), nx);
    fx_.template segment<NV>(0, n).noalias() += Fq.transpose() * Pbp_.template segment<NV>(0, n);
    fx_.template segment<NV>(n, n).noalias() += Fv.transpose() * Pbp_.template segment<NV>(0, n);
    fx_.template segment<NV>(n, n) += Pbp_.template segment<NV>(n, n);
    fw_ = ConstMapVec<NW>(s.qw.data(), nw);
    fw_.template segment<NV>(0, n) += h * Pbp_.template segment<NV>(n, n);
  }

  // When Fww is positive definite only on the null space of Dw (an exact Hessian's negative
  // curvature, which the constraints remove), the stage is solved with F + rho [Dx Dw]^T
  // [Dx Dw] and f + rho [Dx Dw]^T d: the same dw and mu, and the same V_i, since the added
  // 1/2 rho |Dx dx + Dw dw + d|^2 vanishes on the constraint.
  bool augment(const LqStage& s) {
    if (m_ == 0) return false;
    const ConstMapMat<M, NX> Dx(s.Dx.data(), m_, nx_);
    const ConstMapMat<M, NW> Dw(s.Dw.data(), m_, nw_);
    const ConstMapVec<M> d(s.d.data(), m_);
    const double scale = Fww_.cwiseAbs().maxCoeff(), dscale = Dw.cwiseAbs2().rowwise().sum().maxCoeff();
    if (!(dscale > 0.0)) return false;
    for (double rho = 1e2 * (1.0 + scale) / dscale; rho < 1e12 * (1.0 + scale) / dscale; rho *= 1e2) {
      Fww_.noalias() += rho * Dw.transpose() * Dw;
      Fxw_.noalias() += rho * Dx.transpose() * Dw;
      Fxx_.noalias() += rho * Dx.transpose() * Dx;
      fw_.noalias() += rho * Dw.transpose() * d;
      fx_.noalias() += rho * Dx.transpose() * d;
      llt_w_.compute(Fww_);
      if (llt_w_.info() == Eigen::Success) return true;
    }
    return false;
  }

  int nx_, nw_, m_;
  Mat<NX, NX> PA_;
  Mat<NX, NW> PB_;
  Mat<NX, NX> Fxx_;
  Mat<NX, NW> Fxw_;
  Mat<NW, NW> Fww_;
  Mat<M, M> S_;
  Mat<M, NX> R_;
  Mat<NW, NW> Linv_;
  Mat<NW, NX> Ghat_;
  Mat<NW, M> Yhat_;
  Mat<M, M> LSinv_;
  Mat<M, NX> Rhat_;
  Vec<NX> Pbp_, fx_;
  Vec<NW> fw_;
  Vec<M> r_;
  Vec<NW> ghat_;
  Vec<M> rhat_;
  Eigen::LLT<Mat<NW, NW>> llt_w_;
  Eigen::LLT<Mat<M, M>> llt_s_;
};

// Compile-time sizes for the underactuated fixed-base arms of the swing-up family (nv = NV
// joints, one of them passive: nx = 2 nv, nw = nv, m = 1) for nv = 2 .. 4; Dynamic for every
// other problem. Each instantiation costs minutes of compilation, hence so few; the sanitized
// build (IDMPC_RICCATI_FEW_FIXED_SIZES) keeps the four-link arm's only.
#ifdef IDMPC_RICCATI_FEW_FIXED_SIZES
constexpr int kSmallestFixedArm = 4;
#else
constexpr int kSmallestFixedArm = 2;
#endif
template <int NV>
std::unique_ptr<detail::RiccatiStage> armKernel(int nx, int nw, int m) {
  if (nx == 2 * NV && nw == NV && m == 1) return std::make_unique<StageKernel<2 * NV, NV, 1>>(nx, nw, m);
  if constexpr (NV > kSmallestFixedArm) {
    return armKernel<NV - 1>(nx, nw, m);
  } else {
    return std::make_unique<StageKernel<Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>>(nx, nw, m);
  }
}

}  // namespace

RiccatiRecursion::RiccatiRecursion(int N, int nx, int nw, int m, bool fixed_sizes)
    : N_(N), nx_(nx), nw_(nw), m_(m) {
  if (N < 1 || nx < 1 || nw < 0 || m < 0 || m > nw) {
    fail("RiccatiRecursion: need N >= 1, nx >= 1 and 0 <= m <= nw (N = ", N, ", nx = ", nx,
         ", nw = ", nw, ", m = ", m, ")");
  }
  P_.assign(static_cast<size_t>(N + 1), MatrixX::Zero(nx, nx));
  p_.assign(static_cast<size_t>(N + 1), VectorX::Zero(nx));
  gains_.assign(static_cast<size_t>(N),
                Gains{MatrixX::Zero(nw, nx), MatrixX::Zero(m, nx), VectorX::Zero(nw), VectorX::Zero(m)});
  if (fixed_sizes) {
    kernel_ = armKernel<4>(nx, nw, m);
  } else {
    kernel_ = std::make_unique<StageKernel<Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>>(nx, nw, m);
  }
}

RiccatiRecursion::~RiccatiRecursion() = default;
RiccatiRecursion::RiccatiRecursion(RiccatiRecursion&&) noexcept = default;
RiccatiRecursion& RiccatiRecursion::operator=(RiccatiRecursion&&) noexcept = default;

bool RiccatiRecursion::backward(const LqProblem& lq) {
  if (lq.N() != N_ || lq.QN.rows() != nx_ || lq.QN.cols() != nx_ || lq.qN.size() != nx_ ||
      lq.dx0.size() != nx_) {
    fail("RiccatiRecursion: the LqProblem has N = ", lq.N(), ", nx = ", lq.qN.size(),
         "; the recursion was sized for N = ", N_, ", nx = ", nx_);
  }
  for (const LqStage& s : lq.stages) {
    if (s.nx() != nx_ || s.nw() != nw_ || s.m() != m_ || s.A.rows() != nx_ || s.A.cols() != nx_ ||
        s.B.rows() != nx_ || s.B.cols() != nw_ || s.Qxx.rows() != nx_ || s.Qxx.cols() != nx_ ||
        s.Qxw.rows() != nx_ || s.Qxw.cols() != nw_ || s.Qww.rows() != nw_ || s.Qww.cols() != nw_ ||
        s.b.size() != nx_ || s.Dx.rows() != m_ || s.Dx.cols() != nx_ || s.Dw.rows() != m_ || s.Dw.cols() != nw_) {
      fail("RiccatiRecursion: a stage has nx = ", s.nx(), ", nw = ", s.nw(), ", m = ", s.m(),
           " or blocks of other sizes; the recursion was sized for ", nx_, ", ", nw_, ", ", m_);
    }
  }
  P_[static_cast<size_t>(N_)] = lq.QN;
  p_[static_cast<size_t>(N_)] = lq.qN;
  for (int i = N_ - 1; i >= 0; --i) {
    const size_t k = static_cast<size_t>(i);
    Gains& g = gains_[k];
    if (!kernel_->stage(lq.stages[k], P_[k + 1], p_[k + 1], g.K, g.k, g.Kmu, g.kmu, P_[k], p_[k])) return false;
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
