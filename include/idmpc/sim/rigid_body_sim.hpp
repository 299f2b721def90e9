#pragma once

#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/model.hpp"
#include "idmpc/sim/plant.hpp"

namespace idmpc {

/// A closed-loop plant for fixed-base models: forward dynamics by ABA, integrated by RK4
/// with sub-steps, the torque held constant over a control period (zero-order hold). The
/// passive dofs get zero torque (see Plant).
class RigidBodySim final : public Plant {
 public:
  /// Throws idmpc::Error for a model with a free-flyer (this plant has no contacts).
  RigidBodySim(const Model& model, double max_substep);

  void reset(const VectorX& q, const VectorX& v) override;
  /// Advances by dt under the torque tau (nv), with sub-steps of at most max_substep.
  void step(const VectorX& tau, double dt) override;

  const VectorX& q() const override { return q_; }
  const VectorX& v() const override { return v_; }
  double time() const override { return t_; }

 private:
  const Model& model_;
  Data data_;
  double max_substep_;
  double t_ = 0.0;
  VectorX q_, v_, k1q_, k1v_, k2q_, k2v_, k3q_, k3v_, k4q_, k4v_, qt_, vt_, tau_;
};

}  // namespace idmpc
