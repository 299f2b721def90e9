#pragma once

// Residuals r(x) of the cost terms (docs/stage_model.md, costs). A cost term is a residual
// composed with an activation (ocp/cost.hpp): its value a(r(x)), its gradient
// (dr/dx)^T a'(r) and its Gauss-Newton Hessian (dr/dx)^T a''(r) (dr/dx). A residual computes
// r, the vector-Jacobian product (dr/dx)^T w in O(size of what it reads), and its Jacobian
// (for the Hessian) from the knot and the stage's rigid-body pass (KnotPoint::data), never
// from a pass of its own. Its scratch lives in its ResidualData, one per stage, so a residual
// is immutable and one object may serve every stage and thread.
//
// Derivatives in q are in tangent coordinates (right perturbations q (+) dq), as everywhere.

#include <memory>
#include <string>

#include "idmpc/ocp/knot.hpp"
#include "idmpc/ocp/reference.hpp"
#include "idmpc/rbd/model.hpp"
#include "idmpc/spatial/se3.hpp"

namespace idmpc {

/// What a residual reads: knot variables, and which parts of the stage's rigid-body pass.
struct ResidualReads {
  bool q = false, v = false, a = false, u = false, f = false;
  /// oMi, ov, oa and the joint Jacobian J (world axes, at the world origin).
  bool kinematics = false;
  /// The world pass's per-dof columns too (dVdq, ...: computeKinematicsWorld).
  bool kinematic_columns = false;
  /// Whether it reads a, u or f (a terminal cost cannot).
  bool controls() const { return a || u || f; }
  ResidualReads& operator|=(const ResidualReads& o);
};

/// What one residual computes at one knot; a residual may derive its own to keep scratch.
struct ResidualData {
  ResidualData(int dim, const KnotLayout& layout);
  virtual ~ResidualData() = default;
  VectorX r;       // the residual (dim)
  MatrixX J;       // dr/dz (dim x layout.size()), z as in KnotLayout; by calcJacobian
  KnotGradient g;  // scratch of the default calcJacobian (one row at a time)
  VectorX e;       // scratch (dim)
};

class Residual {
 public:
  virtual ~Residual() = default;
  virtual int dim() const = 0;
  virtual ResidualReads reads() const = 0;
  /// A short name for messages ("frame placement 'tool0'").
  virtual std::string describe() const = 0;
  /// Throws idmpc::Error if it does not fit a problem on `model` with u of size nu and f of
  /// size nf. The default checks nothing.
  virtual void check(const Model& model, int nu, int nf) const;
  /// Its data, sized once (setup allocates, evaluation does not).
  virtual std::unique_ptr<ResidualData> createData(const KnotLayout& layout) const;
  /// d.r = r(x).
  virtual void calc(const KnotPoint& x, ResidualData& d) const = 0;
  /// g += (dr/dx)^T w, after calc at the same x.
  virtual void addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w,
                      KnotGradient& g) const = 0;
  /// d.J = dr/dz, after calc at the same x. The default assembles it row by row from addVjp.
  virtual void calcJacobian(const KnotPoint& x, ResidualData& d) const;
  /// When dr/dz is the identity on one block of z = [dq, v, a, u, f] (KnotLayout) and zero
  /// elsewhere, that block's index (0 .. 4 in that order), so that the cost's fused pass
  /// (CostSum::linearize) needs neither the Jacobian nor its products; -1 otherwise (the
  /// default).
  virtual int identityBlock() const { return -1; }
};

/// How a configuration error is measured.
///  - Coordinates: r = q - q_ref over all nq coordinates (a free-flyer's quaternion entries
///    included, as in the paper's Table 3).
///  - Tangent:     r = q (-) q_ref (nv).
enum class ConfigurationError { Coordinates, Tangent };

/// r = q - q_ref or q (-) q_ref (q_ref: nq, possibly time-varying).
class ConfigurationResidual : public Residual {
 public:
  ConfigurationResidual(const Model& model, Reference q_ref,
                        ConfigurationError form = ConfigurationError::Coordinates);
  int dim() const override { return form_ == ConfigurationError::Coordinates ? model_.nq : model_.nv; }
  ResidualReads reads() const override;
  std::string describe() const override { return "configuration"; }
  void check(const Model& model, int nu, int nf) const override;
  std::unique_ptr<ResidualData> createData(const KnotLayout& layout) const override;
  void calc(const KnotPoint& x, ResidualData& d) const override;
  void addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w, KnotGradient& g) const override;
  /// The dq block for vector-space joints only (nq = nv: both forms are q - q_ref there).
  int identityBlock() const override { return model_.nq == model_.nv ? 0 : -1; }

 private:
  const Model& model_;
  Reference ref_;
  ConfigurationError form_;
};

/// Which knot variable a residual reads.
enum class KnotVariable { Velocity, Acceleration, Torque, Force };

/// r = x - x_ref for x one of v, a, u or f (x_ref zero when not given); size: nv for v and
/// a, the size of u or f of the problem otherwise.
class VariableResidual : public Residual {
 public:
  VariableResidual(KnotVariable variable, int size, Reference ref = Reference());
  int dim() const override { return size_; }
  ResidualReads reads() const override;
  std::string describe() const override;
  void check(const Model& model, int nu, int nf) const override;
  void calc(const KnotPoint& x, ResidualData& d) const override;
  void addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w, KnotGradient& g) const override;
  void calcJacobian(const KnotPoint& x, ResidualData& d) const override;
  int identityBlock() const override { return 1 + static_cast<int>(variable_); }

 private:
  const VectorX& pick(const KnotPoint& x) const;
  KnotVariable variable_;
  int size_;
  Reference ref_;
};

/// A placement as the 7 entries of a Reference: [p (3); quaternion x, y, z, w]. The second
/// form writes into `out` (7) without allocating, for a Reference::function.
VectorX placementToVector(const SE3& M);
void placementToVector(const SE3& M, Eigen::Ref<VectorX> out);
/// The placement of such a vector (the quaternion normalised; a sampled reference is thus
/// interpolated linearly and renormalised).
SE3 placementFromVector(const Eigen::Ref<const VectorX>& x);

/// What the residuals on one frame share: the model, the frame, the reference and the checks.
class FrameResidual : public Residual {
 public:
  std::string describe() const override;
  void check(const Model& model, int nu, int nf) const override;
  int frame() const { return frame_; }

 protected:
  /// `kind` names the residual in messages; `ref_size` is the reference's required size (0:
  /// the reference may also be empty).
  FrameResidual(const Model& model, const std::string& frame, Reference ref, const char* kind,
                int ref_size, bool may_be_empty = false);
  const Model& model_;
  int frame_;
  Reference ref_;
  const char* kind_;
};

/// r = log6(M_ref^-1 oMf) (6: linear, angular, in the frame's axes): the SE(3) error of a
/// frame's placement. M_ref: a Reference of 7 entries (placementToVector).
class FramePlacementResidual : public FrameResidual {
 public:
  FramePlacementResidual(const Model& model, const std::string& frame, Reference M_ref);
  FramePlacementResidual(const Model& model, const std::string& frame, const SE3& M_ref);
  int dim() const override { return 6; }
  ResidualReads reads() const override;
  std::unique_ptr<ResidualData> createData(const KnotLayout& layout) const override;
  void calc(const KnotPoint& x, ResidualData& d) const override;
  void addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w, KnotGradient& g) const override;
  void calcJacobian(const KnotPoint& x, ResidualData& d) const override;
};

/// r = p(q) - p_ref (3, world axes): the position of a frame's origin.
class FrameTranslationResidual : public FrameResidual {
 public:
  FrameTranslationResidual(const Model& model, const std::string& frame, Reference p_ref);
  int dim() const override { return 3; }
  ResidualReads reads() const override;
  std::unique_ptr<ResidualData> createData(const KnotLayout& layout) const override;
  void calc(const KnotPoint& x, ResidualData& d) const override;
  void addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w, KnotGradient& g) const override;
  void calcJacobian(const KnotPoint& x, ResidualData& d) const override;
};

/// r = V(q, v) - V_ref (6: linear, angular): the spatial velocity of a frame in its own axes
/// (V_ref zero when not given). Its q-derivative needs the world pass's columns
/// (ResidualReads::kinematic_columns).
class FrameVelocityResidual : public FrameResidual {
 public:
  FrameVelocityResidual(const Model& model, const std::string& frame, Reference V_ref = Reference());
  int dim() const override { return 6; }
  ResidualReads reads() const override;
  std::unique_ptr<ResidualData> createData(const KnotLayout& layout) const override;
  void calc(const KnotPoint& x, ResidualData& d) const override;
  void addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w, KnotGradient& g) const override;
  void calcJacobian(const KnotPoint& x, ResidualData& d) const override;
};

/// r = c(q) - c_ref (3, world axes): the position of the centre of mass.
class CenterOfMassResidual : public Residual {
 public:
  CenterOfMassResidual(const Model& model, Reference c_ref);
  int dim() const override { return 3; }
  ResidualReads reads() const override;
  std::string describe() const override { return "centre of mass"; }
  void check(const Model& model, int nu, int nf) const override;
  std::unique_ptr<ResidualData> createData(const KnotLayout& layout) const override;
  void calc(const KnotPoint& x, ResidualData& d) const override;
  void addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w, KnotGradient& g) const override;
  void calcJacobian(const KnotPoint& x, ResidualData& d) const override;

 private:
  const Model& model_;
  Reference ref_;
  double mass_ = 0.0;
  std::vector<double> subtree_mass_;  // per body
};

}  // namespace idmpc
