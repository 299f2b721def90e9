#include "idmpc/ocp/reference.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

#include <algorithm>

#include "idmpc/error.hpp"

namespace idmpc {

Reference::Reference(VectorX value)
    : kind_(Kind::Constant), size_(static_cast<int>(value.size())), value_(std::move(value)) {}

Reference Reference::function(int size, Function fn) {
  if (size < 0) fail("Reference::function: negative size ", size);
  if (!fn) fail("Reference::function: empty function");
  Reference r;
  r.kind_ = Kind::Function;
  r.size_ = size;
  r.fn_ = std::move(fn);
  return r;
}

Reference Reference::trajectory(std::vector<double> times, MatrixX values) {
  if (times.empty()) fail("Reference::trajectory: no samples");
  if (static_cast<Eigen::Index>(times.size()) != values.cols()) {
    fail("Reference::trajectory: ", times.size(), " times but ", values.cols(), " value columns");
  }
  for (size_t k = 1; k < times.size(); ++k) {
    if (!(times[k] > times[k - 1])) {
      fail("Reference::trajectory: times must increase (sample ", k, ": ", times[k], " after ",
           times[k - 1], ")");
    }
  }
  Reference r;
  r.kind_ = Kind::Trajectory;
  r.size_ = static_cast<int>(values.rows());
  r.times_ = std::move(times);
  r.values_ = std::move(values);
  return r;
}

void Reference::evaluate(double t, Eigen::Ref<VectorX> out) const {
  switch (kind_) {
    case Kind::Constant:
      out = value_;
      return;
    case Kind::Function:
      fn_(t, out);
      return;
    case Kind::Trajectory: {
      if (t <= times_.front()) {
        out = values_.col(0);
        return;
      }
      if (t >= times_.back()) {
        out = values_.col(values_.cols() - 1);
        return;
      }
      const auto it = std::upper_bound(times_.begin(), times_.end(), t);
      const Eigen::Index k = it - times_.begin();
      const double s = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
      out = (1.0 - s) * values_.col(k - 1) + s * values_.col(k);
      return;
    }
  }
}

Weight Weight::diagonal(VectorX d) {
  for (Eigen::Index k = 0; k < d.size(); ++k) {
    if (!(d[k] >= 0.0) || !std::isfinite(d[k])) {
      fail("Weight::diagonal: entry ", k, " is negative or not finite (", d[k], ")");
    }
  }
  Weight w;
  w.diag_ = true;
  w.d_ = std::move(d);
  return w;
}

Weight Weight::full(MatrixX W) {
  if (W.rows() != W.cols()) fail("Weight::full: matrix is ", W.rows(), " x ", W.cols());
  if (!W.allFinite()) fail("Weight::full: matrix has non-finite entries");
  if ((W - W.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + W.cwiseAbs().maxCoeff())) {
    fail("Weight::full: matrix is not symmetric");
  }
  if (W.size() > 0) {
    const double lmin = Eigen::SelfAdjointEigenSolver<MatrixX>(W, Eigen::EigenvaluesOnly).eigenvalues()[0];
    if (lmin < -1e-12 * (1.0 + W.cwiseAbs().maxCoeff())) {
      fail("Weight::full: matrix is not positive semidefinite (smallest eigenvalue ", lmin, ")");
    }
  }
  Weight w;
  w.diag_ = false;
  w.W_ = std::move(W);
  return w;
}

void Weight::apply(const Eigen::Ref<const VectorX>& e, Eigen::Ref<VectorX> out) const {
  if (diag_) {
    out = d_.cwiseProduct(e);
  } else {
    out.noalias() = W_ * e;
  }
}

void Weight::addTo(Eigen::Ref<MatrixX> H, double scale) const {
  if (diag_) {
    H.diagonal() += scale * d_;
  } else {
    H += scale * W_;
  }
}

double Weight::halfQuadratic(const Eigen::Ref<const VectorX>& e) const {
  if (diag_) return 0.5 * e.dot(d_.cwiseProduct(e));
  return 0.5 * e.dot(W_ * e);
}

}  // namespace idmpc
