#pragma once

#include <vector>

#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// Inverse dynamics by the recursive Newton-Euler algorithm: tau = M(q) a + C(q, v) v + g(q).
/// q: nq, v: nv, a: nv. Returns data.tau (nv). Also fills liMi, v, a_gf and f (the subtree
/// forces), the pass rneaVjp reads.
const VectorX& rnea(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef a);

/// Inverse dynamics with external forces at frames: tau = M a + C v + g - sum_k J_k^T f_k,
/// where f stacks the forces of `forces` in order (3 entries for a Point force, world-aligned at
/// the frame origin; 6 for a Surface wrench in the frame's axes). Also fills data.oMi.
const VectorX& rnea(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef a,
                    const std::vector<FrameForce>& forces, ConstVecRef f);

/// Writes the body forces of frame forces into data.fext (needs data.oMi for Point forces).
void frameForcesToBodies(const Model& model, Data& data, const std::vector<FrameForce>& forces,
                         ConstVecRef f);

/// C(q, v) v + g(q), in data.nle.
const VectorX& nonLinearEffects(const Model& model, Data& data, ConstVecRef q, ConstVecRef v);
/// g(q), in data.g.
const VectorX& computeGravity(const Model& model, Data& data, ConstVecRef q);

}  // namespace idmpc
