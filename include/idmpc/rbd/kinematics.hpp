#pragma once

#include <Eigen/Core>

#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// The axes a frame quantity is expressed in.
///  - Local:             the frame's own axes (and origin).
///  - LocalWorldAligned: at the frame origin, world axes.
///  - World:             spatial quantities at the world origin, world axes.
enum class ReferenceFrame { Local, LocalWorldAligned, World };

using ConstVecRef = const Eigen::Ref<const VectorX>&;

/// Placements liMi, oMi of all bodies. q: nq.
void forwardKinematics(const Model& model, Data& data, ConstVecRef q);
/// ... and body velocities data.v (local). v: nv.
void forwardKinematics(const Model& model, Data& data, ConstVecRef q, ConstVecRef v);
/// ... and body accelerations data.a (local, without gravity). a: nv.
void forwardKinematics(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef a);

/// data.oMf for every frame, from data.oMi (call forwardKinematics first).
void updateFramePlacements(const Model& model, Data& data);
/// The placement of one frame in the world, from data.oMi.
SE3 framePlacement(const Model& model, const Data& data, int frame);
/// Spatial velocity of a frame, from data.oMi and data.v.
Motion frameVelocity(const Model& model, const Data& data, int frame, ReferenceFrame rf);
/// Spatial acceleration of a frame (d/dt of the body twist), from data.a.
Motion frameAcceleration(const Model& model, const Data& data, int frame, ReferenceFrame rf);
/// Classical acceleration of the frame origin (second time derivative of its position) and
/// angular acceleration, in the axes of rf (World is treated as LocalWorldAligned).
Motion frameClassicalAcceleration(const Model& model, const Data& data, int frame,
                                  ReferenceFrame rf);

/// Placements and the world-frame joint Jacobian columns data.J (6 x nv: each column the
/// spatial motion, at the world origin in world axes, of a unit velocity of that dof).
void computeJointJacobians(const Model& model, Data& data, ConstVecRef q);
/// The 6 x nv Jacobian of a frame in rf, from data.J and data.oMi (computeJointJacobians
/// first). Columns of dofs that do not move the frame are zero. J must be 6 x nv.
void getFrameJacobian(const Model& model, const Data& data, int frame, ReferenceFrame rf,
                      Eigen::Ref<Matrix6X> J);
/// Convenience: computeJointJacobians then getFrameJacobian.
void computeFrameJacobian(const Model& model, Data& data, ConstVecRef q, int frame,
                          ReferenceFrame rf, Eigen::Ref<Matrix6X> J);

}  // namespace idmpc
