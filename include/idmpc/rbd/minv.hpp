#pragma once

#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// M(q)^-1 without forming M, by the articulated-body recursions (Carpentier 2018).
/// q: nq. Returns data.Minv (nv x nv, symmetric).
const MatrixX& computeMinverse(const Model& model, Data& data, ConstVecRef q);

}  // namespace idmpc
