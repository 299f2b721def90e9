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

/// M(q)^-1 w on the articulated-body factorisation already in data, for about a third of the
/// cost of minvTimes: only the bias and acceleration sweeps, without velocity and gravity.
/// Precondition: the last algorithm that wrote data.liMi, Yaba, U, Dinv was aba() (either
/// overload) or minvTimes() at the q of interest (abaVjp and abaVjpAfterAba keep them too;
/// crba, computeMinverse, the derivative routines and the kinematics do not).
/// Returns data.minv_w (nv); leaves data.ddq alone. Also writes data.pB, uB and lsigma (the body
/// accelerations of qdd = M^-1 w at v = 0, g = 0). w: nv.
const VectorX& minvTimesAfterAba(const Model& model, Data& data, ConstVecRef w);

}  // namespace idmpc
