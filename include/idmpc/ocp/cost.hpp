#pragma once

// Costs of the optimal control problem. A stage cost L(t, q, v, a, u, f) and a terminal cost
// phi(t, q, v) are each a weighted sum of named terms (CostSum). Every term gives its value
// and adds its gradient (q in tangent coordinates). Terms a user writes derive from CostTerm.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "idmpc/ocp/knot.hpp"
#include "idmpc/ocp/reference.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

class CostTerm {
 public:
  virtual ~CostTerm() = default;
  virtual double value(const KnotPoint& x) const = 0;
  /// g += d value / d x.
  virtual void addGradient(const KnotPoint& x, KnotGradient& g) const = 0;
  /// Whether the term reads a, u or f (such terms cannot be terminal costs).
  virtual bool usesControls() const { return true; }
  /// Whether the term reads a (the forward-dynamics formulation penalises accelerations
  /// through velocity differences instead, eq. 40).
  virtual bool usesAcceleration() const { return false; }
  /// Whether the term reads f.
  virtual bool usesForces() const { return false; }
  /// A copy with its own scratch buffers, for evaluating stages on several threads. A term
  /// that returns null (the default) keeps a problem on one thread.
  virtual std::shared_ptr<CostTerm> clone() const { return nullptr; }
  /// Throws idmpc::Error if the term does not fit the sizes (nu: size of u, nf: size of f).
  virtual void check(const Model& model, int nu, int nf) const { (void)model, (void)nu, (void)nf; }
};

/// How a configuration error is measured.
///  - Coordinates: e = q - q_ref over all nq coordinates (a free-flyer's quaternion entries
///    included, as in the paper's Table 3); weight nq x nq.
///  - Tangent:     e = q (-) q_ref (nv); weight nv x nv.
enum class ConfigurationError { Coordinates, Tangent };

/// 1/2 e^T W e with e the configuration error.
class ConfigurationCost : public CostTerm {
 public:
  ConfigurationCost(const Model& model, Weight W, Reference q_ref,
                    ConfigurationError form = ConfigurationError::Coordinates);
  double value(const KnotPoint& x) const override;
  void addGradient(const KnotPoint& x, KnotGradient& g) const override;
  bool usesControls() const override { return false; }
  void check(const Model& model, int nu, int nf) const override;
  std::shared_ptr<CostTerm> clone() const override {
    return std::make_shared<ConfigurationCost>(*this);
  }

 private:
  const Model& model_;
  Weight W_;
  Reference ref_;
  ConfigurationError form_;
  mutable VectorX qref_, e_, We_, tmp_;
};

/// Which knot variable a quadratic term weighs.
enum class KnotVariable { Velocity, Acceleration, Torque, Force };

/// 1/2 (x - x_ref)^T W (x - x_ref) on v, a, u or f (x_ref zero when not given).
class QuadraticCost : public CostTerm {
 public:
  QuadraticCost(KnotVariable variable, Weight W, Reference ref = Reference());
  double value(const KnotPoint& x) const override;
  void addGradient(const KnotPoint& x, KnotGradient& g) const override;
  bool usesControls() const override { return variable_ != KnotVariable::Velocity; }
  bool usesAcceleration() const override { return variable_ == KnotVariable::Acceleration; }
  bool usesForces() const override { return variable_ == KnotVariable::Force; }
  void check(const Model& model, int nu, int nf) const override;
  std::shared_ptr<CostTerm> clone() const override { return std::make_shared<QuadraticCost>(*this); }

 private:
  const VectorX& pick(const KnotPoint& x) const;
  KnotVariable variable_;
  Weight W_;
  Reference ref_;
  mutable VectorX xref_, e_, We_;
};

/// A weighted sum of named terms.
class CostSum {
 public:
  void add(std::string name, std::shared_ptr<const CostTerm> term, double weight = 1.0);
  double value(const KnotPoint& x) const;
  void addGradient(const KnotPoint& x, KnotGradient& g) const;
  void check(const Model& model, int nu, int nf, bool terminal) const;
  bool usesAcceleration() const;
  bool usesForces() const;
  /// A deep copy (every term cloned), or false if a term cannot be cloned.
  bool cloneInto(CostSum& out) const;
  bool empty() const { return terms_.empty(); }
  size_t size() const { return terms_.size(); }
  const std::string& name(size_t k) const { return terms_[k].name; }

 private:
  struct Entry {
    std::string name;
    std::shared_ptr<const CostTerm> term;
    double weight;
  };
  std::vector<Entry> terms_;
  mutable KnotGradient scratch_;
};

}  // namespace idmpc
