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
const VectorX& aba(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef tau,
                   const std::vector<FrameForce>& forces, ConstVecRef f);

/// M(q)^-1 w in O(n), by the articulated-body recursions without velocity and gravity.
/// Returns data.ddq (overwritten). q: nq, w: nv.
const VectorX& minvTimes(const Model& model, Data& data, ConstVecRef q, ConstVecRef w);

/// M(q)^-1 w on the articulated-body factorisation already in data (liMi, U, Dinv), for a
/// quarter to a third of the cost of minvTimes: only the bias and acceleration sweeps, without
/// velocity and gravity. Precondition (checked: an idmpc::Error otherwise): the last algorithm
/// on data was aba(), minvTimes() or computeAbaDerivatives() at the q of interest;
/// minvTimesAfterAba and abaVjpAfterAba read the factorisation and keep it, so any number of
/// them may follow. Returns data.minv_w (nv) and leaves data.ddq alone; also writes data.pB,
/// uB, Ubar and lsigma (the body accelerations of qdd = M^-1 w at v = 0 without gravity). w: nv.
const VectorX& minvTimesAfterAba(const Model& model, Data& data, ConstVecRef w);

}  // namespace idmpc
