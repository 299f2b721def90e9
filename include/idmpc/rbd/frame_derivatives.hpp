#pragma once

// Derivatives of frame kinematics, for contact constraints. A point frame (3-D contact) has
// position p, velocity pdot and classical acceleration pddot, world-aligned; a surface frame
// (6-D contact) has its spatial velocity and acceleration in its own axes. All derivatives
// are in tangent coordinates and need a world pass first: computeKinematicsWorld (or
// computeRneaWorld, computeRneaDerivatives) for all of them; framePointVjp and the frame values
// read only oMi, ov, oa and J, which worldMotionsFromLocal also provides after rnea() with
// forces. Each checks that the data holds what it reads (an idmpc::Error otherwise).

#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// The world-frame forward pass the derivatives use: oMi, J (world S), ov, oa (without
/// gravity), dVdq, dAdq, dAdq_nog, dAdv. q: nq, v, a: nv.
void computeKinematicsWorld(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                            ConstVecRef a);

/// World position, velocity and classical acceleration of a frame origin, from the world pass.
Vec3 framePointPosition(const Model& model, const Data& data, int frame);
Vec3 framePointVelocity(const Model& model, const Data& data, int frame);
Vec3 framePointAcceleration(const Model& model, const Data& data, int frame);

/// Partial derivatives of a point frame's p, pdot, pddot (each 3 x nv). d p/dq = d pdot/dv =
/// d pddot/da = the point Jacobian, returned as dp_dq.
void framePointDerivatives(const Model& model, const Data& data, int frame,
                           Eigen::Ref<Matrix3X> dp_dq, Eigen::Ref<Matrix3X> dpdot_dq,
                           Eigen::Ref<Matrix3X> dpddot_dq, Eigen::Ref<Matrix3X> dpddot_dv);

/// Accumulates the vector-Jacobian products of cp p + cv pdot + ca pddot (a Baumgarte
/// combination) with w (3): out_dq += w^T d(.)/dq, out_dv += w^T d(.)/dv, out_da += ...,
/// in O(depth of the frame), a few cross products per body on the path.
void framePointVjp(const Model& model, const Data& data, int frame, const Vec3& w, double cp,
                   double cv, double ca, Eigen::Ref<VectorX> out_dq, Eigen::Ref<VectorX> out_dv,
                   Eigen::Ref<VectorX> out_da);

/// The 6-D velocity and spatial acceleration of a frame in its own axes.
Motion frameSurfaceVelocity(const Model& model, const Data& data, int frame);
Motion frameSurfaceAcceleration(const Model& model, const Data& data, int frame);

/// Their partial derivatives (each 6 x nv); d V/dv = d A/da = the local frame Jacobian.
void frameSurfaceDerivatives(const Model& model, const Data& data, int frame,
                             Eigen::Ref<Matrix6X> dV_dq, Eigen::Ref<Matrix6X> dV_dv,
                             Eigen::Ref<Matrix6X> dA_dq, Eigen::Ref<Matrix6X> dA_dv);

/// Accumulates w^T of cv V + ca A (w: 6) into out_dq, out_dv, out_da, and cp w^T J_local into
/// out_dq (the first-order change of the frame placement in local coordinates).
void frameSurfaceVjp(const Model& model, const Data& data, int frame, const Vec6& w, double cp,
                     double cv, double ca, Eigen::Ref<VectorX> out_dq, Eigen::Ref<VectorX> out_dv,
                     Eigen::Ref<VectorX> out_da);

}  // namespace idmpc
