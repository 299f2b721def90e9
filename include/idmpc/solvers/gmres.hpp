#pragma once

// GMRES(kmax) without restarts for A x = b with a matrix-free A, warm-started from x. The
// small least-squares problem is reduced by Givens rotations; all storage is allocated by the
// constructor.
//
// The Krylov basis is orthogonalised by modified Gram-Schmidt by default. Its inner loop is
// one fused pass per basis vector (w -= h_i v_i, then h_{i+1} = v_{i+1} . w while w is in the
// L1 cache), so each step reads the basis once; classical Gram-Schmidt applied twice, written
// as matrix-vector products over the basis, reads it four times. At C/GMRES sizes (n ~ 1000,
// kmax ~ 400, a basis of 3 MB that lives in L3) the reads are the cost: modified Gram-Schmidt
// takes about a third of the time (bench_update), and GMRES with it is backward stable (Paige,
// Rozloznik and Strakos, 2006). ClassicalTwice keeps the basis orthogonal to machine
// precision, for problems that need it.

#include <cmath>

#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

enum class Orthogonalization { Modified, ClassicalTwice };

namespace detail {

/// w -= d a, then returns b . w: one pass over a, b and w.
inline double subtractThenDot(int n, double d, const double* __restrict a,
                              const double* __restrict b, double* __restrict w) {
  constexpr int kLanes = 32;  // independent partial sums: several SIMD registers in flight
  double acc[kLanes] = {};
  int r = 0;
  for (; r + kLanes <= n; r += kLanes) {
    // The next basis vector streams from L3 with a non-temporal hint, so that it does not push
    // the residual evaluation's working set out of L2 (only inside the vector).
    if (r + 5 * kLanes <= n) {
      __builtin_prefetch(b + r + 4 * kLanes, 0, 0);
      __builtin_prefetch(b + r + 4 * kLanes + 8, 0, 0);
      __builtin_prefetch(b + r + 4 * kLanes + 16, 0, 0);
      __builtin_prefetch(b + r + 4 * kLanes + 24, 0, 0);
    }
    for (int l = 0; l < kLanes; ++l) {
      const double x = w[r + l] - d * a[r + l];
      w[r + l] = x;
      acc[l] += b[r + l] * x;
    }
  }
  double s = 0.0;
  for (; r < n; ++r) {
    const double x = w[r] - d * a[r];
    w[r] = x;
    s += b[r] * x;
  }
  for (int l = 0; l < kLanes; ++l) s += acc[l];
  return s;
}

}  // namespace detail

class Gmres {
 public:
  Gmres(int n, int kmax, Orthogonalization orthogonalization = Orthogonalization::Modified)
      : n_(n),
        kmax_(kmax),
        orthogonalization_(orthogonalization),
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
  Orthogonalization orthogonalization() const { return orthogonalization_; }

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
      orthogonalize(k);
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
  /// Makes w_ orthogonal to V_.leftCols(k + 1) and writes the coefficients to H_.col(k).
  void orthogonalize(int k) {
    auto hk = H_.col(k).head(k + 1);
    if (orthogonalization_ == Orthogonalization::Modified) {
      const double* V = V_.data();
      double* w = w_.data();
      double d = V_.col(0).dot(w_);
      for (int i = 0; i < k; ++i) {
        hk[i] = d;
        d = detail::subtractThenDot(n_, d, V + static_cast<Eigen::Index>(i) * n_,
                                    V + static_cast<Eigen::Index>(i + 1) * n_, w);
      }
      hk[k] = d;
      w_.noalias() -= d * V_.col(k);
      return;
    }
    // Classical Gram-Schmidt, twice: h = V^T w, w -= V h.
    auto Vk = V_.leftCols(k + 1);
    auto h = h_.head(k + 1);
    h.noalias() = Vk.transpose() * w_;
    w_.noalias() -= Vk * h;
    hk = h;
    h.noalias() = Vk.transpose() * w_;
    w_.noalias() -= Vk * h;
    hk += h;
  }

  int n_, kmax_;
  Orthogonalization orthogonalization_;
  MatrixX V_, H_;
  VectorX cs_, sn_, g_, y_, h_, w_, Av_;
};

}  // namespace idmpc
