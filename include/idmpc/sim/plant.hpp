#pragma once

// What a closed loop acts on: a simulated (or real) robot that takes a generalized torque and
// reports its state in idmpc's layout (docs/conventions.md). Every plant applies the same
// passive-joint semantics: the entries of tau on passive dofs (and on a free-flyer's six) are
// ignored, since no actuator can apply them. With an effort limit set, every plant saturates
// the torque as motors at their peak torque do (docs/conventions.md, Plants).

#include <string>
#include <vector>

#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

/// A wrench on a body, in world axes at the body's centre of mass, from t_begin (inclusive)
/// to t_end (exclusive) of simulated time: the push of MujocoSim::addExternalWrench and
/// RigidBodySim::addExternalWrench.
struct ExternalWrench {
  std::string body;
  Vec3 force = Vec3::Zero();   ///< N
  Vec3 torque = Vec3::Zero();  ///< N m
  double t_begin = 0.0, t_end = 0.0;
};

class Plant {
 public:
  virtual ~Plant() = default;
  /// Sets the state (q: nq, v: nv) and zeroes the time. Throws idmpc::Error on wrong sizes or
  /// non-finite entries.
  virtual void reset(const VectorX& q, const VectorX& v) = 0;
  /// Advances by dt > 0 under tau (nv), held constant (zero-order hold). Throws idmpc::Error on
  /// a wrong size or a dt that is not finite and positive or needs more than kMaxSubsteps
  /// sub-steps. A non-finite tau, or a state that stops being finite, leaves the last finite
  /// state in place and sets failure(): a plant never returns a NaN state silently.
  virtual void step(const VectorX& tau, double dt) = 0;
  /// The most sub-steps one step takes (dt = 1e9 s at 1 ms would be 1e12).
  static constexpr double kMaxSubsteps = 1e7;
  /// The state after the last reset or step.
  virtual const VectorX& q() const = 0;
  virtual const VectorX& v() const = 0;
  virtual double time() const = 0;
  /// Empty while the simulation is trustworthy; otherwise what went wrong (for example
  /// MuJoCo's own instability warnings), and the state must not be used as a result.
  virtual const std::string& failure() const { return no_failure_; }

  /// Actuator saturation, off until set: every later step applies each entry of tau clamped to
  /// [-limit_k, limit_k] (an infinite entry leaves its dof unbounded). Model::effort_limit is
  /// the URDF's. Throws idmpc::Error unless limit has nv entries, each >= 0 and not NaN.
  void setEffortLimit(const VectorX& limit);
  /// The torque the last step applied: tau after the saturation, entries on passive and
  /// free-flyer dofs zero. Empty before the first step.
  const VectorX& appliedTorque() const { return applied_; }

 protected:
  /// The torque a step applies for tau (size nv, finite, already checked by the plant):
  /// saturated, passive and free-flyer entries zeroed; it is appliedTorque() afterwards.
  /// `unactuated` lists the dofs no actuator drives.
  const VectorX& saturate(const VectorX& tau, const std::vector<int>& unactuated);

 private:
  std::string no_failure_;
  VectorX effort_limit_;  ///< empty: no saturation
  VectorX applied_;
};

}  // namespace idmpc
