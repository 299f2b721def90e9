#pragma once

#include <cstdint>
#include <random>

#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// q (+) v: the configuration reached from q by the constant velocity v in unit time
/// (on SE(3) for a free-flyer: M exp6(v), v in the local frame). q: nq, v: nv, out: nq.
void integrate(const Model& model, ConstVecRef q, ConstVecRef v, Eigen::Ref<VectorX> out);
VectorX integrate(const Model& model, ConstVecRef q, ConstVecRef v);

/// q1 (-) q0: the velocity v with q0 (+) v = q1 (log6(M0^-1 M1) for a free-flyer). out: nv.
void difference(const Model& model, ConstVecRef q0, ConstVecRef q1, Eigen::Ref<VectorX> out);
VectorX difference(const Model& model, ConstVecRef q0, ConstVecRef q1);

/// The neutral configuration: zeros, identity quaternions.
VectorX neutralConfiguration(const Model& model);

/// A random configuration: 1-dof joints uniform within their limits (limits wider than
/// [-pi, pi] for revolute or [-1, 1] for prismatic joints are clipped to those), free-flyer
/// positions uniform in [-1, 1]^3 and orientations uniform on SO(3).
VectorX randomConfiguration(const Model& model, std::mt19937& rng);

/// Normalises the quaternions of q in place.
void normalizeConfiguration(const Model& model, Eigen::Ref<VectorX> q);

/// Throws idmpc::Error naming the argument if x has the wrong size or a non-finite entry.
void checkVector(ConstVecRef x, Eigen::Index size, const char* what);

}  // namespace idmpc
