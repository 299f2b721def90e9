#pragma once

// Restarted-free GMRES(kmax) for A x = b with a matrix-free A, warm-started from x: the
// Krylov basis is orthogonalised by classical Gram-Schmidt applied twice, written as
// matrix-vector products over the basis (fast on large problems), and the small least-squares
// problem is reduced by Givens rotations. All storage is allocated by the constructor.

#include <cmath>

#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

class Gmres {
 public:
  Gmres(int n, int kmax)
      : n_(n),
        kmax_(kmax),
        V_(MatrixX::Zero(n, kmax + 1)),
        H_(MatrixX::Zero(kmax + 1, kmax)),
        cs_(VectorX::Zero(kmax)),
        sn_(VectorX::Zero(kmax)),
        g_(VectorX::Zero(kmax + 1)),
        y_(VectorX::Zero(kmax)),
        h_(VectorX::Zero(kmax + 1)),
        w_(VectorX::Zero(n)),
        Av_(VectorX::Zero(n)) {}

  int size() const { return n_; }
  int kmax() const { return kmax_; }

  /// Improves x (the initial guess on entry) towards A x = b with at most kmax Krylov steps.
  /// apply(v, out) computes out = A v. Returns the number of steps taken; `residual` gets
  /// the estimated ||b - A x|| at the end.
  template <typename Apply>
  int solve(Apply&& apply, const VectorX& b, VectorX& x, double& residual, double tol = 0.0) {
    apply(x, Av_);
    w_ = b - Av_;
    const double beta = w_.norm();
    residual = beta;
    if (!(beta > 0.0) || !std::isfinite(beta)) return 0;
    V_.col(0) = w_ / beta;
    g_.setZero();
    g_[0] = beta;
    int k = 0;
    for (; k < kmax_; ++k) {
      apply(V_.col(k), w_);
      // Classical Gram-Schmidt, twice: h = V^T w, w -= V h.
      auto Vk = V_.leftCols(k + 1);
      auto hk = h_.head(k + 1);
      hk.noalias() = Vk.transpose() * w_;
      w_.noalias() -= Vk * hk;
      H_.col(k).head(k + 1) = hk;
      hk.noalias() = Vk.transpose() * w_;
      w_.noalias() -= Vk * hk;
      H_.col(k).head(k + 1) += hk;
      const double hnext = w_.norm();
      H_(k + 1, k) = hnext;
      // Apply the previous rotations to the new column, then make a new one.
      for (int j = 0; j < k; ++j) {
        const double a = H_(j, k), c = H_(j + 1, k);
        H_(j, k) = cs_[j] * a + sn_[j] * c;
        H_(j + 1, k) = -sn_[j] * a + cs_[j] * c;
      }
      const double a = H_(k, k), c = H_(k + 1, k);
      const double r = std::hypot(a, c);
      cs_[k] = r > 0.0 ? a / r : 1.0;
      sn_[k] = r > 0.0 ? c / r : 0.0;
      H_(k, k) = r;
      H_(k + 1, k) = 0.0;
      g_[k + 1] = -sn_[k] * g_[k];
      g_[k] = cs_[k] * g_[k];
      residual = std::abs(g_[k + 1]);
      if (!(hnext > 1e-300) || residual <= tol) {
        ++k;
        break;
      }
      V_.col(k + 1) = w_ / hnext;
    }
    // Back substitution for y, then x += V y.
    for (int i = k - 1; i >= 0; --i) {
      double s = g_[i];
      for (int j = i + 1; j < k; ++j) s -= H_(i, j) * y_[j];
      y_[i] = H_(i, i) != 0.0 ? s / H_(i, i) : 0.0;
    }
    x.noalias() += V_.leftCols(k) * y_.head(k);
    return k;
  }

 private:
  int n_, kmax_;
  MatrixX V_, H_;
  VectorX cs_, sn_, g_, y_, h_, w_, Av_;
};

}  // namespace idmpc
