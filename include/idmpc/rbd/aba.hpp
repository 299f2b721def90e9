#pragma once

#include <vector>

#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// Forward dynamics by the articulated-body algorithm: ddq = M^-1 (tau - C v - g).
/// q: nq, v: nv, tau: nv. Returns data.ddq.
const VectorX& aba(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef tau);

/// Forward dynamics with external forces at frames (see rnea for the layout of f).
const VectorX& aba(const Model& model,
                   Data& data,
                   ConstVecRef q,
                   ConstVecRef v,
                   ConstVecRef tau,
                   const std::vector<FrameForce>& forces,
                   ConstVecRef f);

/// M(q)^-1 w in O(n), by the articulated-body recursions without velocity and gravity.
/// Returns data.ddq (overwritten). q: nq, w: nv.
const VectorX& minvTimes(const Model& model, Data& data, ConstVecRef q, ConstVecRef w);

}  // namespace idmpc
