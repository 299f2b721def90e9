#pragma once

// Costs of the optimal control problem (docs/stage_model.md, costs). A stage cost
// L(t, q, v, a, u, f) and a terminal cost phi(t, q, v) are each a weighted sum of named
// terms (CostSum); a term is a residual (ocp/residual.hpp) composed with an activation,
// w * a(r(x)). Every term gives its value, its gradient (q in tangent coordinates) and its
// Gauss-Newton Hessian w (dr/dx)^T a''(r) (dr/dx). A CostSum is immutable once built; what
// it computes at a knot lives in a CostData (CostSum::createData), one per stage.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "idmpc/ocp/knot.hpp"
#include "idmpc/ocp/reference.hpp"
#include "idmpc/ocp/residual.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// a(r): a scalar function of a residual, with its gradient and Hessian in r.
class Activation {
 public:
  virtual ~Activation() = default;
  virtual int dim() const = 0;
  /// a(r); g: scratch of dim() entries (what gradient() writes), so that value() need not
  /// allocate.
  virtual double value(const VectorX& r, VectorX& g) const = 0;
  /// g = da/dr.
  virtual void gradient(const VectorX& r, VectorX& g) const = 0;
  /// a(r) with g = da/dr (CostSum::linearize); the default calls value() and gradient().
  virtual double valueAndGradient(const VectorX& r, VectorX& g) const;
  /// H += scale d2a/dr2 (H: dim x dim).
  virtual void addHessian(const VectorX& r, double scale, Eigen::Ref<MatrixX> H) const = 0;
};

/// a(r) = 1/2 r^T W r, W diagonal or full (Weight).
class QuadraticActivation : public Activation {
 public:
  explicit QuadraticActivation(Weight W) : W_(std::move(W)) {}
  int dim() const override { return W_.size(); }
  double value(const VectorX& r, VectorX& g) const override;
  void gradient(const VectorX& r, VectorX& g) const override { W_.apply(r, g); }
  /// value() leaves W r in g: one product for both.
  double valueAndGradient(const VectorX& r, VectorX& g) const override { return value(r, g); }
  void addHessian(const VectorX& r, double scale, Eigen::Ref<MatrixX> H) const override;
  const Weight& weight() const { return W_; }

 private:
  Weight W_;
};

/// What a CostSum computes at one knot: per term its residual data and activation scratch.
struct CostData {
  struct Term {
    std::unique_ptr<ResidualData> residual;
    VectorX grad;  // a'(r), then scaled by the term's weight
    MatrixX hess;  // a''(r)
    MatrixX JtH;   // J^T a''(r)
  };
  std::vector<Term> terms;
};

/// A weighted sum of named terms.
class CostSum {
 public:
  /// w * 1/2 r^T W r.
  void add(std::string name, std::shared_ptr<const Residual> residual, Weight W,
           double weight = 1.0);
  /// w * a(r).
  void add(std::string name, std::shared_ptr<const Residual> residual,
           std::shared_ptr<const Activation> activation, double weight = 1.0);

  /// The data of one knot (allocates; do it at setup).
  CostData createData(const KnotLayout& layout) const;
  double value(const KnotPoint& x, CostData& d) const;
  /// g += dL/dx.
  void addGradient(const KnotPoint& x, CostData& d, KnotGradient& g) const;
  /// H += sum_k w_k J_k^T a_k''(r_k) J_k over z = [dq, v, a, u, f] (KnotLayout): the
  /// Gauss-Newton Hessian (exact for residuals linear in z, such as v - v_ref).
  void addGaussNewtonHessian(const KnotPoint& x, CostData& d, Eigen::Ref<MatrixX> H) const;
  /// All three in one pass, for the Newton linearisation: returns value(), g += dL/dx and
  /// H += the Gauss-Newton Hessian, each residual computed once and its gradient taken
  /// through the Jacobian the Hessian needs (J^T w a'(r)); a residual whose Jacobian is an
  /// identity block (Residual::identityBlock) adds w a'(r) and w a''(r) to that block.
  double linearize(const KnotPoint& x, CostData& d, KnotGradient& g, Eigen::Ref<MatrixX> H) const;

  /// Throws idmpc::Error if a term does not fit (nu: size of u, nf: size of f), or, for a
  /// terminal cost, reads a, u or f.
  void check(const Model& model, int nu, int nf, bool terminal) const;
  /// The union of what the terms read.
  ResidualReads reads() const;
  bool empty() const { return terms_.empty(); }
  size_t size() const { return terms_.size(); }
  const std::string& name(size_t k) const { return terms_[k].name; }
  const Residual& residual(size_t k) const { return *terms_[k].residual; }

 private:
  struct Entry {
    std::string name;
    std::shared_ptr<const Residual> residual;
    std::shared_ptr<const Activation> activation;
    double weight;
  };
  std::vector<Entry> terms_;
};

}  // namespace idmpc
