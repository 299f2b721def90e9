#pragma once

// Analytical derivatives of inverse dynamics (Carpentier and Mansard, RSS 2018), derived and
// written in the world frame, and their vector-Jacobian products in O(n).
//
// Derivatives are taken in tangent coordinates: column k of d tau / d q is the derivative
// along q (+) eps e_k (for a free-flyer: M exp6(eps e_k), a local perturbation). With
// external forces at frames (see rnea.hpp), world-aligned point forces keep their world
// direction while the contact point moves with q; surface wrenches move with the frame.

#include <vector>

#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// RNEA in the world frame, keeping what the derivatives need: data.ov, oa_gf, oa, oY, oh,
/// oF (subtree forces), J (world motion subspaces), dVdq, dAdq, dAdv, dAdq_nog, oMi.
/// Returns data.tau (the same value as rnea()).
const VectorX& computeRneaWorld(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                                ConstVecRef a);
const VectorX& computeRneaWorld(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                                ConstVecRef a, const std::vector<FrameForce>& forces,
                                ConstVecRef f);

/// d tau / d q in data.dtau_dq, d tau / d v in data.dtau_dv, d tau / d a = M in data.M
/// (all nv x nv), and tau in data.tau.
void computeRneaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                            ConstVecRef a);
/// The same with external forces; also d tau / d f (nv x dim f) into dtau_df, which is
/// -J_k^T per force (the world-aligned point Jacobian for Point, the local frame Jacobian
/// for Surface).
void computeRneaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                            ConstVecRef a, const std::vector<FrameForce>& forces, ConstVecRef f,
                            Eigen::Ref<MatrixX> dtau_df);

/// The vector-Jacobian products of inverse dynamics at the state of the last rnea() call on
/// data, in O(n) and in local body frames: w^T d tau/dq, w^T d tau/dv and w^T M (each nv, the
/// products with the matrices of computeRneaDerivatives), for about the cost of one more rnea
/// call. rnea() comes first so that w may depend on tau (the inverse-dynamics OCP's
/// beta = L_u + Sbar nu + C_u^T mu). Pass the v and a of that rnea() call. Precondition
/// (checked: an idmpc::Error otherwise): the last algorithm on data was rnea() (or
/// nonLinearEffects, computeGravity), with the same frame forces as here. The forces overload
/// also writes w^T d tau/d f into wdf (dim f). w: nv. (Defined in aba_derivatives.cpp, with the
/// forward-dynamics products it shares its sweep with.)
void rneaVjp(const Model& model, Data& data, ConstVecRef v, ConstVecRef a, ConstVecRef w,
             Eigen::Ref<VectorX> wdq, Eigen::Ref<VectorX> wdv, Eigen::Ref<VectorX> wda);
void rneaVjp(const Model& model, Data& data, ConstVecRef v, ConstVecRef a,
             const std::vector<FrameForce>& forces, ConstVecRef f, ConstVecRef w,
             Eigen::Ref<VectorX> wdq, Eigen::Ref<VectorX> wdv, Eigen::Ref<VectorX> wda,
             Eigen::Ref<VectorX> wdf);

/// After rnea() with frame forces (which fills oMi) or aba(): the world quantities that
/// framePointVjp and the frame values read (ov, oa without gravity, oa_gf, J), from the local
/// ones. The per-dof columns of computeKinematicsWorld are not filled.
void worldMotionsFromLocal(const Model& model, Data& data);

}  // namespace idmpc
