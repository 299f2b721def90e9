#include "idmpc/sim/rigid_body_sim.hpp"

#include <cmath>

#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"

namespace idmpc {

RigidBodySim::RigidBodySim(const Model& model, double max_substep)
    : model_(model), data_(model), max_substep_(max_substep) {
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.joints[i].kind == JointKind::FreeFlyer) {
      fail("RigidBodySim: the model has a free-flyer joint '", model.joint_names[i],
           "'; use MujocoSim for floating-base robots");
    }
  }
  if (!(max_substep > 0.0)) fail("RigidBodySim: max_substep must be > 0, got ", max_substep);
  const int n = model.nv;
  q_ = v_ = k1q_ = k1v_ = k2q_ = k2v_ = k3q_ = k3v_ = k4q_ = k4v_ = qt_ = vt_ = tau_ =
      VectorX::Zero(n);
}

void RigidBodySim::reset(const VectorX& q, const VectorX& v) {
  if (q.size() != model_.nq || v.size() != model_.nv) {
    fail("RigidBodySim::reset: sizes ", q.size(), ", ", v.size(), " for nq = ", model_.nq,
         ", nv = ", model_.nv);
  }
  if (!q.allFinite() || !v.allFinite()) fail("RigidBodySim::reset: q or v is not finite");
  q_ = q;
  v_ = v;
  t_ = 0.0;
}

void RigidBodySim::step(const VectorX& tau_in, double dt) {
  if (tau_in.size() != model_.nv) {
    fail("RigidBodySim::step: tau has ", tau_in.size(), " entries, nv = ", model_.nv);
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) fail("RigidBodySim::step: dt must be > 0, got ", dt);
  tau_ = tau_in;
  for (int k : model_.passive_dofs) tau_[k] = 0.0;  // no actuator (see Plant)
  const VectorX& tau = tau_;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / max_substep_ - 1e-9)));
  const double h = dt / n;
  for (int s = 0; s < n; ++s) {
    // RK4 on (q, v) (a vector space for fixed-base models).
    k1q_ = v_;
    k1v_ = aba(model_, data_, q_, v_, tau);
    qt_ = q_ + 0.5 * h * k1q_;
    vt_ = v_ + 0.5 * h * k1v_;
    k2q_ = vt_;
    k2v_ = aba(model_, data_, qt_, vt_, tau);
    qt_ = q_ + 0.5 * h * k2q_;
    vt_ = v_ + 0.5 * h * k2v_;
    k3q_ = vt_;
    k3v_ = aba(model_, data_, qt_, vt_, tau);
    qt_ = q_ + h * k3q_;
    vt_ = v_ + h * k3v_;
    k4q_ = vt_;
    k4v_ = aba(model_, data_, qt_, vt_, tau);
    q_ += (h / 6.0) * (k1q_ + 2.0 * k2q_ + 2.0 * k3q_ + k4q_);
    v_ += (h / 6.0) * (k1v_ + 2.0 * k2v_ + 2.0 * k3v_ + k4v_);
  }
  t_ += dt;
}

}  // namespace idmpc
