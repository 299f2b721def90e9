#pragma once

#include <memory>
#include <string>
#include <vector>

#include "idmpc/ocp/knot.hpp"
#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/model.hpp"
#include "idmpc/spatial/se3.hpp"

namespace idmpc {

/// A contact of the horizon: a frame held at a reference. A Point contact constrains the
/// frame origin to p_ref (3 rows, world-aligned) and carries a 3-D world-aligned force; a
/// Surface contact constrains the whole placement to M_ref (6 rows: log6(M_ref^-1 oMf),
/// then the 6-D frame velocity and acceleration in the frame's axes) and carries a 6-D
/// wrench in the frame's axes.
struct Contact {
  std::string frame;
  ContactType type = ContactType::Point;
  Vec3 p_ref = Vec3::Zero();
  SE3 M_ref = SE3::Identity();
};

/// Baumgarte's stabilisation: Psi = psi_a + k_v psi_v + k_q psi (docs/conventions.md, Baumgarte).
struct Baumgarte {
  double k_v = 0.0;
  double k_q = 0.0;
};

/// A user equality constraint C(t, q, v, a, u, f) = 0 of dimension dim().
class EqualityConstraint {
 public:
  virtual ~EqualityConstraint() = default;
  virtual int dim() const = 0;
  virtual void value(const KnotPoint& x, Eigen::Ref<VectorX> C) const = 0;
  /// g += mu^T dC/dx (q in tangent coordinates).
  virtual void addVjp(const KnotPoint& x, const Eigen::Ref<const VectorX>& mu,
                      KnotGradient& g) const = 0;
};

using EqualityConstraints = std::vector<std::shared_ptr<const EqualityConstraint>>;

}  // namespace idmpc
