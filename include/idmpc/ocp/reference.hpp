#pragma once

#include <functional>
#include <vector>

#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

/// A reference that may vary with time: a constant, a function of t, or a trajectory sampled
/// at increasing times (linear interpolation, held constant outside the samples).
class Reference {
 public:
  using Function = std::function<void(double t, Eigen::Ref<VectorX> out)>;

  Reference() = default;
  /// A constant reference.
  explicit Reference(VectorX value);
  static Reference constant(VectorX value) { return Reference(std::move(value)); }
  /// out = fn(t); fn must write `size` entries and must not allocate if the caller needs
  /// allocation-free evaluation.
  static Reference function(int size, Function fn);
  /// Samples: times (increasing), values with one column per time.
  static Reference trajectory(std::vector<double> times, MatrixX values);

  int size() const { return size_; }
  bool isTimeVarying() const { return kind_ != Kind::Constant; }
  /// The reference at time t (the constant for a constant reference).
  void evaluate(double t, Eigen::Ref<VectorX> out) const;

 private:
  enum class Kind { Constant, Function, Trajectory };
  Kind kind_ = Kind::Constant;
  int size_ = 0;
  VectorX value_;
  Function fn_;
  std::vector<double> times_;
  MatrixX values_;
};

/// A weight matrix: diagonal (stored as a vector, entries >= 0) or full (symmetric positive
/// semidefinite, checked by its smallest eigenvalue).
class Weight {
 public:
  Weight() = default;
  static Weight diagonal(VectorX d);
  static Weight full(MatrixX W);
  static Weight scaledIdentity(int n, double s) { return diagonal(VectorX::Constant(n, s)); }

  int size() const { return static_cast<int>(diag_ ? d_.size() : W_.rows()); }
  /// out = W e.
  void apply(const Eigen::Ref<const VectorX>& e, Eigen::Ref<VectorX> out) const;
  /// 1/2 e^T W e (allocation-free for a diagonal weight; a full one forms W e).
  double halfQuadratic(const Eigen::Ref<const VectorX>& e) const;
  /// H += scale W (H: size x size).
  void addTo(Eigen::Ref<MatrixX> H, double scale) const;

 private:
  bool diag_ = true;
  VectorX d_;
  MatrixX W_;
};

}  // namespace idmpc
