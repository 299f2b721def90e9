#pragma once

// Inequality constraints g(x) >= 0 of a stage (docs/inequalities.md): joint position,
// velocity and torque limits from the model, a unilateral normal force and a friction cone
// per point contact, and the interface a user's own term implements. Each gives its value
// and its Jacobian over z = [dq, v, a, u, f] (KnotLayout; q in tangent coordinates), from the
// knot alone. A stage model holds a list of them (InverseDynamicsStage, ForwardDynamicsStage);
// the Newton solver enforces them by a primal-dual interior point method (docs/inequalities.md).

#include <memory>
#include <string>
#include <vector>

#include "idmpc/ocp/constraints.hpp"
#include "idmpc/ocp/knot.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

class InequalityConstraint {
 public:
  virtual ~InequalityConstraint() = default;
  virtual int dim() const = 0;
  /// A short name for messages ("friction cone at 'LF_FOOT'").
  virtual std::string describe() const = 0;
  /// Throws idmpc::Error if it does not fit a stage on `model` with u of size nu and f of size
  /// nf. The default checks nothing.
  virtual void check(const Model& model, int nu, int nf) const;
  /// g = g(x) (dim), feasible where every entry is >= 0.
  virtual void value(const KnotPoint& x, Eigen::Ref<VectorX> g) const = 0;
  /// J = dg/dz (dim x KnotLayout size), overwritten.
  virtual void jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const = 0;
  /// The offset in f of the contact the term belongs to, or -1 for none. A stage where that
  /// contact is inactive (its force pinned to zero) drops the term's rows: they read g = 1
  /// with a zero Jacobian there (docs/inequalities.md, "Contact schedule").
  virtual int forceSlot() const { return -1; }
  /// The columns of z (of `layout`) where the Jacobian may be nonzero, a superset; the
  /// default is every column. The stage's interior-point terms visit only these
  /// (docs/inequalities.md, "Condensing").
  virtual std::vector<int> support(const KnotLayout& layout) const;
  /// Whether g is affine in z (q through its tangent coordinates), so that a step moves it by
  /// exactly alpha times its linearisation. The Newton solver keeps such a row, once
  /// feasible, feasible at every iterate (docs/inequalities.md, "Affine rows"). The default
  /// is false.
  virtual bool affine() const { return false; }
};

using InequalityConstraints = std::vector<std::shared_ptr<const InequalityConstraint>>;

/// Which range JointPositionLimits keeps q in: the <limit> range, or the <safety_controller>
/// soft range within it.
enum class LimitRange { Hard, Soft };

/// q_j - lower_j >= 0 and upper_j - q_j >= 0 for every 1-dof joint with a finite bound
/// (continuous joints have none); rows in joint order, lower then upper.
class JointPositionLimits : public InequalityConstraint {
 public:
  explicit JointPositionLimits(const Model& model, LimitRange range = LimitRange::Hard);
  int dim() const override { return static_cast<int>(rows_.size()); }
  std::string describe() const override { return "joint position limits"; }
  void check(const Model& model, int nu, int nf) const override;
  void value(const KnotPoint& x, Eigen::Ref<VectorX> g) const override;
  void jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const override;
  std::vector<int> support(const KnotLayout& layout) const override;
  bool affine() const override { return true; }  // q_j (+) dq_j = q_j + dq_j: 1-dof joints

 private:
  struct Row {
    int iq, iv;
    double bound, sign;  // g = sign (q - bound)
  };
  int nq_, nv_;
  std::vector<Row> rows_;
};

/// v_max_j - v_j >= 0 and v_j + v_max_j >= 0 for every dof with a finite velocity limit.
class JointVelocityLimits : public InequalityConstraint {
 public:
  explicit JointVelocityLimits(const Model& model);
  int dim() const override { return 2 * static_cast<int>(dofs_.size()); }
  std::string describe() const override { return "joint velocity limits"; }
  void check(const Model& model, int nu, int nf) const override;
  void value(const KnotPoint& x, Eigen::Ref<VectorX> g) const override;
  void jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const override;
  std::vector<int> support(const KnotLayout& layout) const override;
  bool affine() const override { return true; }

 private:
  int nv_;
  std::vector<int> dofs_;
  std::vector<double> limit_;
};

/// effort_j - u_j >= 0 and u_j + effort_j >= 0 for every actuated dof with a finite effort
/// limit. u is the stage's torque: in the inverse-dynamics formulation u = ID(q, v, a, f) -
/// d (nv entries), a function of the stage's variables, which the stage condenses through the
/// RNEA derivatives; in the forward one the actuated torques (nu = nactuated entries).
class TorqueLimits : public InequalityConstraint {
 public:
  explicit TorqueLimits(const Model& model);
  /// The same with one limit for every actuated dof instead of the model's efforts (positive
  /// and finite; idmpc::Error otherwise).
  TorqueLimits(const Model& model, double limit);
  int dim() const override { return 2 * static_cast<int>(dofs_.size()); }
  std::string describe() const override { return "torque limits"; }
  /// u of size nv (ID) or nactuated (FD).
  void check(const Model& model, int nu, int nf) const override;
  void value(const KnotPoint& x, Eigen::Ref<VectorX> g) const override;
  void jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const override;
  std::vector<int> support(const KnotLayout& layout) const override;
  /// Affine in z; where u is a function of the stage's variables (the ID formulation), the
  /// stage does not count its rows as affine.
  bool affine() const override { return true; }

 private:
  int index(const KnotPoint& x, size_t k) const;
  int nv_;
  std::vector<int> dofs_;     // v indices
  std::vector<int> actuated_; // their position among the actuated dofs
  std::vector<double> limit_;
};

/// The force slot of the point contact at `frame` among `contacts` (the stage's declared
/// contacts, in order: 3 entries per point contact, 6 per surface contact). Throws
/// idmpc::Error naming the frame when no declared contact is there or it is not a point
/// contact (`who` names the caller).
int pointContactSlot(const std::vector<Contact>& contacts, const std::string& frame, const char* who);

/// f_z >= 0: the point contact at `frame` pushes on the ground (world z, the flat ground's
/// normal; its force is world-aligned, docs/conventions.md).
class UnilateralContactForce : public InequalityConstraint {
 public:
  UnilateralContactForce(const std::vector<Contact>& contacts, const std::string& frame);
  int dim() const override { return 1; }
  std::string describe() const override { return "unilateral force at '" + frame_ + "'"; }
  void check(const Model& model, int nu, int nf) const override;
  void value(const KnotPoint& x, Eigen::Ref<VectorX> g) const override;
  void jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const override;
  int forceSlot() const override { return slot_; }
  std::vector<int> support(const KnotLayout& layout) const override;
  bool affine() const override { return true; }

 private:
  std::string frame_;
  int slot_, nf_;
};

/// How FrictionCone approximates ||f_t|| <= mu f_z (both inner approximations, so that a
/// force that satisfies them does not slip; docs/inequalities.md):
///  - Pyramid: the regular polygon of `faces` sides inscribed in the cone's section,
///    mu cos(pi / faces) f_z - (cos th_k f_x + sin th_k f_y) >= 0, th_k = 2 pi k / faces
///    (faces = 4: |f_x|, |f_y| <= mu f_z / sqrt 2). Linear.
///  - Smooth: mu f_z - sqrt(f_x^2 + f_y^2 + eps^2) >= 0, one row, smooth everywhere and
///    convex; it asks for f_z >= eps / mu.
enum class FrictionConeForm { Pyramid, Smooth };

class FrictionCone : public InequalityConstraint {
 public:
  /// mu > 0 and finite, faces >= 3 (Pyramid), eps > 0 (Smooth); else idmpc::Error.
  FrictionCone(const std::vector<Contact>& contacts, const std::string& frame, double mu,
               FrictionConeForm form = FrictionConeForm::Pyramid, int faces = 4, double eps = 1e-3);
  int dim() const override { return form_ == FrictionConeForm::Pyramid ? faces_ : 1; }
  std::string describe() const override { return "friction cone at '" + frame_ + "'"; }
  void check(const Model& model, int nu, int nf) const override;
  void value(const KnotPoint& x, Eigen::Ref<VectorX> g) const override;
  void jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const override;
  int forceSlot() const override { return slot_; }
  std::vector<int> support(const KnotLayout& layout) const override;
  bool affine() const override { return form_ == FrictionConeForm::Pyramid; }
  double mu() const { return mu_; }

 private:
  std::string frame_;
  int slot_, nf_;
  double mu_;
  FrictionConeForm form_;
  int faces_;
  double eps_;
  std::vector<double> cos_, sin_;  // the pyramid's face directions
};

/// A FrictionCone (the pyramid of 4 faces, coefficient mu) and a UnilateralContactForce for
/// every point contact among `contacts`, in their order: the terms that keep a legged robot's
/// planned forces on the ground without slipping. idmpc::Error for a bad mu (FrictionCone).
InequalityConstraints contactForceTerms(const std::vector<Contact>& contacts, double mu);

}  // namespace idmpc
