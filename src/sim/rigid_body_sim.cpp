#include "idmpc/sim/rigid_body_sim.hpp"

#include <cmath>

#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/kinematics.hpp"

namespace idmpc {

RigidBodySim::RigidBodySim(const Model& model, double max_substep)
    : model_(model), data_(model_), max_substep_(max_substep) {
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.joints[i].kind == JointKind::FreeFlyer) {
      fail("RigidBodySim: the model has a free-flyer joint '", model.joint_names[i],
           "'; use MujocoSim for floating-base robots");
    }
  }
  if (!(max_substep > 0.0)) fail("RigidBodySim: max_substep must be > 0, got ", max_substep);
  const int n = model.nv;
  q_ = v_ = k1q_ = k1v_ = k2q_ = k2v_ = k3q_ = k3v_ = k4q_ = k4v_ = qt_ = vt_ = tau_ =
      tau_total_ = VectorX::Zero(n);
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
  failure_.clear();
}

bool RigidBodySim::wrenchesAt(double t) const {
  for (const Window& w : wrenches_) {
    if (t >= w.wrench.t_begin && t < w.wrench.t_end) return true;
  }
  return false;
}

// ABA under tau_ plus the generalized force of the wrenches active at t: for a world wrench
// (f, n) at the centre of mass c of body b, the wrench at the world origin is (f, n + c x f),
// and dof k of b's support gets S_k . (f, n + c x f) with S_k the k-th column of data.J
// (world motion at the origin, docs/conventions.md, Spatial algebra): tau_k = (J^T w)_k.
const VectorX& RigidBodySim::acceleration(const VectorX& q, const VectorX& v, double t) {
  if (!wrenchesAt(t)) return aba(model_, data_, q, v, tau_);
  tau_total_ = tau_;
  computeJointJacobians(model_, data_, q);
  for (const Window& w : wrenches_) {
    if (t < w.wrench.t_begin || t >= w.wrench.t_end) continue;
    const Vec3 c = data_.oMi[w.body].actPoint(model_.inertias[w.body].com());
    const Vec3& f = w.wrench.force;
    const Vec3 n = w.wrench.torque + c.cross(f);
    for (int j = w.body; j > 0; j = model_.parents[j]) {
      const JointModel& joint = model_.joints[j];
      for (int k = joint.idx_v; k < joint.idx_v + joint.nv; ++k) {
        tau_total_[k] += data_.J.col(k).head<3>().dot(f) + data_.J.col(k).tail<3>().dot(n);
      }
    }
  }
  return aba(model_, data_, q, v, tau_total_);
}

void RigidBodySim::step(const VectorX& tau_in, double dt) {
  if (tau_in.size() != model_.nv) {
    fail("RigidBodySim::step: tau has ", tau_in.size(), " entries, nv = ", model_.nv);
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) fail("RigidBodySim::step: dt must be > 0, got ", dt);
  const double substeps = std::max(1.0, std::ceil(dt / max_substep_ - 1e-9));
  if (substeps > kMaxSubsteps) {
    fail("RigidBodySim::step: dt = ", dt, " s needs ", substeps, " sub-steps of at most ", max_substep_,
         " s; one step takes at most ", kMaxSubsteps);
  }
  if (!failure_.empty()) return;  // the state is no longer trusted (see Plant)
  if (!tau_in.allFinite()) {
    failure_ = "RigidBodySim: a non-finite torque at t = " + std::to_string(t_) + " s; the state is the last finite one";
    return;
  }
  tau_ = saturate(tau_in, model_.passive_dofs);  // no actuator on passive dofs (see Plant)
  const int n = static_cast<int>(substeps);
  const double h = dt / n;
  q_prev_ = q_;  // the last finite state, should this step leave it
  v_prev_ = v_;
  for (int s = 0; s < n; ++s) {
    const double ts = t_ + s * h;  // the wrenches of the sub-step's start (as MujocoSim)
    // RK4 on (q, v) (a vector space for fixed-base models).
    k1q_ = v_;
    k1v_ = acceleration(q_, v_, ts);
    qt_ = q_ + 0.5 * h * k1q_;
    vt_ = v_ + 0.5 * h * k1v_;
    k2q_ = vt_;
    k2v_ = acceleration(qt_, vt_, ts);
    qt_ = q_ + 0.5 * h * k2q_;
    vt_ = v_ + 0.5 * h * k2v_;
    k3q_ = vt_;
    k3v_ = acceleration(qt_, vt_, ts);
    qt_ = q_ + h * k3q_;
    vt_ = v_ + h * k3v_;
    k4q_ = vt_;
    k4v_ = acceleration(qt_, vt_, ts);
    q_ += (h / 6.0) * (k1q_ + 2.0 * k2q_ + 2.0 * k3q_ + k4q_);
    v_ += (h / 6.0) * (k1v_ + 2.0 * k2v_ + 2.0 * k3v_ + k4v_);
  }
  t_ += dt;
  if (!q_.allFinite() || !v_.allFinite()) {
    q_ = q_prev_;
    v_ = v_prev_;
    failure_ = "RigidBodySim: the state stopped being finite at t = " + std::to_string(t_) +
               " s; the state is the last finite one";
  }
}

int RigidBodySim::bodyIndex(const std::string& body, const char* function) const {
  for (int i = 1; i < model_.nbodies; ++i) {
    if (model_.body_names[i] == body) return i;
  }
  std::string names;
  for (int i = 1; i < model_.nbodies; ++i) names += (i > 1 ? ", " : "") + model_.body_names[i];
  fail("RigidBodySim::", function, ": no body named '", body, "' (the bodies: ", names, ")");
}

void RigidBodySim::addExternalWrench(const ExternalWrench& wrench) {
  const int id = bodyIndex(wrench.body, "addExternalWrench");
  if (!wrench.force.allFinite() || !wrench.torque.allFinite() || !std::isfinite(wrench.t_begin) ||
      !std::isfinite(wrench.t_end) || wrench.t_end < wrench.t_begin) {
    fail("RigidBodySim::addExternalWrench on '", wrench.body,
         "': the force, torque and times must be finite and t_end >= t_begin");
  }
  wrenches_.push_back({id, wrench});
}

void RigidBodySim::scaleBodyMass(const std::string& body, double scale) {
  const int id = bodyIndex(body, "scaleBodyMass");
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    fail("RigidBodySim::scaleBodyMass of '", body, "': the scale must be finite and > 0, got ",
         scale);
  }
  // m, h = m c and I about the body origin all scale: c stays, I about c scales (inertia.hpp).
  Inertia& I = model_.inertias[id];
  I = Inertia(scale * I.m, scale * I.h, scale * I.I);
}

void RigidBodySim::addPayload(const std::string& body, double mass, const Vec3& position) {
  const int id = bodyIndex(body, "addPayload");
  if (!(mass >= 0.0) || !std::isfinite(mass) || !position.allFinite()) {
    fail("RigidBodySim::addPayload on '", body, "': the mass must be finite and >= 0 (got ", mass,
         ") and the position finite");
  }
  model_.appendInertia(id, Inertia::FromMassComInertia(mass, position, Mat3::Zero()));
}

double RigidBodySim::bodyMass(const std::string& body) const {
  return model_.inertias[bodyIndex(body, "bodyMass")].m;
}

}  // namespace idmpc
