#pragma once

#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// The joint-space inertia matrix M(q) by the composite rigid-body algorithm, in world axes.
/// q: nq. Returns data.M (nv x nv, both triangles filled). Also fills oMi and data.J.
const MatrixX& crba(const Model& model, Data& data, ConstVecRef q);

}  // namespace idmpc
