#pragma once

#include <string>
#include <vector>

#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/model.hpp"
#include "idmpc/sim/plant.hpp"

namespace idmpc {

/// A closed-loop plant for fixed-base models: forward dynamics by ABA, integrated by RK4
/// with sub-steps, the torque held constant over a control period (zero-order hold). The
/// passive dofs get zero torque (see Plant).
///
/// Perturbations the controller's model does not know, as MujocoSim has them: wrenches on a
/// body for a time window (a push), and changes of the plant's own copy of the model (a body's
/// mass scaled, a payload added). Bodies are named as the model's bodies (the URDF links).
class RigidBodySim final : public Plant {
 public:
  /// Throws idmpc::Error for a model with a free-flyer (this plant has no contacts). The plant
  /// keeps its own copy of the model, which the perturbations change.
  RigidBodySim(const Model& model, double max_substep);

  void reset(const VectorX& q, const VectorX& v) override;
  /// Advances by dt under the torque tau (nv), with sub-steps of at most max_substep. A
  /// wrench acts on a sub-step when the sub-step starts inside its window, as its generalized
  /// force J^T w (J: the body's Jacobian at its centre of mass, docs/conventions.md, Plants).
  void step(const VectorX& tau, double dt) override;

  const VectorX& q() const override { return q_; }
  const VectorX& v() const override { return v_; }
  double time() const override { return t_; }
  const std::string& failure() const override { return failure_; }

  /// Adds a wrench window (see ExternalWrench). Throws idmpc::Error for an unknown body, a
  /// non-finite entry or t_end < t_begin.
  void addExternalWrench(const ExternalWrench& wrench);
  void clearExternalWrenches() { wrenches_.clear(); }
  /// Multiplies the mass and the rotational inertia of a body by scale > 0, the centre of mass
  /// kept (MujocoSim::scaleBodyMass). Throws idmpc::Error for an unknown body or a scale that
  /// is not finite and positive.
  void scaleBodyMass(const std::string& body, double scale);
  /// Adds a point mass (kg, >= 0) at `position` in the body's frame, e.g. a payload in the
  /// gripper. Throws idmpc::Error for an unknown body or a negative or non-finite value.
  void addPayload(const std::string& body, double mass, const Vec3& position);
  double bodyMass(const std::string& body) const;
  /// The plant's model, with the changes above.
  const Model& model() const { return model_; }

 private:
  struct Window {
    int body;
    ExternalWrench wrench;
  };
  int bodyIndex(const std::string& body, const char* function) const;
  bool wrenchesAt(double t) const;
  const VectorX& acceleration(const VectorX& q, const VectorX& v, double t);

  Model model_;
  Data data_;
  double max_substep_;
  double t_ = 0.0;
  std::vector<Window> wrenches_;
  std::string failure_;
  VectorX q_, v_, k1q_, k1v_, k2q_, k2v_, k3q_, k3v_, k4q_, k4v_, qt_, vt_, tau_, tau_total_, q_prev_, v_prev_;
};

}  // namespace idmpc
