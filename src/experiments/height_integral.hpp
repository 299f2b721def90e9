#pragma once

// Integral action on the base height, shared by the twist and the walk (docs/experiments.md,
// "Perturbed twists"): the problem is told of a vertical force on the base
// (InverseDynamicsOcp::setDisturbance), gain * the integral of (reference - measured height)
// dt, at most `limit` either way. It stands for the weight the model lacks.

#include <algorithm>

#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/spatial/fwd.hpp"

namespace idmpc::experiments {

class HeightIntegral {
 public:
  /// gain in N / (m s) (0: off), limit in N, the reference height in m, dt the control period.
  HeightIntegral(double gain, double limit, double reference, double dt, int nv)
      : gain_(gain), limit_(limit), reference_(reference), dt_(dt), disturbance_(VectorX::Zero(nv)) {}

  /// One control period at the measured free-flyer configuration q (q[2] the height, q[3:7]
  /// the quaternion x, y, z, w); a non-finite q leaves the integral as it is.
  void update(const VectorX& q, InverseDynamicsOcp& ocp) {
    if (gain_ <= 0.0 || !q.head<7>().allFinite()) return;
    extra_weight_ = std::clamp(extra_weight_ + gain_ * (reference_ - q[2]) * dt_, -limit_, limit_);
    // The free-flyer's generalized force of a world force on the base: R^T F (conventions).
    const Mat3 R = Quat(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
    disturbance_.head<3>() = R.transpose() * Vec3(0.0, 0.0, -extra_weight_);
    ocp.setDisturbance(disturbance_);
  }
  /// The estimated extra weight, N.
  double extraWeight() const { return extra_weight_; }

 private:
  double gain_, limit_, reference_, dt_;
  double extra_weight_ = 0.0;
  VectorX disturbance_;
};

}  // namespace idmpc::experiments
