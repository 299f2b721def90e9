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
const VectorX& computeRneaWorld(const Model& model,
                                Data& data,
                                ConstVecRef q,
                                ConstVecRef v,
                                ConstVecRef a,
                                const std::vector<FrameForce>& forces,
                                ConstVecRef f);

/// d tau / d q in data.dtau_dq, d tau / d v in data.dtau_dv, d tau / d a = M in data.M
/// (all nv x nv), and tau in data.tau.
void computeRneaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                            ConstVecRef a);
/// The same with external forces; also d tau / d f (nv x dim f) into dtau_df, which is
/// -J_k^T per force (the world-aligned point Jacobian for Point, the local frame Jacobian
/// for Surface).
void computeRneaDerivatives(const Model& model,
                            Data& data,
                            ConstVecRef q,
                            ConstVecRef v,
                            ConstVecRef a,
                            const std::vector<FrameForce>& forces,
                            ConstVecRef f,
                            Eigen::Ref<MatrixX> dtau_df);

/// Vector-Jacobian products at the state of the last computeRneaWorld call, in O(n):
/// w^T d tau/dq, w^T d tau/dv, w^T M (each nv). Pass the same forces and f as to
/// computeRneaWorld (or none). w: nv.
void rneaVjp(const Model& model,
             Data& data,
             ConstVecRef w,
             Eigen::Ref<VectorX> wdq,
             Eigen::Ref<VectorX> wdv,
             Eigen::Ref<VectorX> wda);
void rneaVjp(const Model& model,
             Data& data,
             const std::vector<FrameForce>& forces,
             ConstVecRef f,
             ConstVecRef w,
             Eigen::Ref<VectorX> wdq,
             Eigen::Ref<VectorX> wdv,
             Eigen::Ref<VectorX> wda,
             Eigen::Ref<VectorX> wdf);

/// Inverse dynamics and its vector-Jacobian products in one call, in local body frames, for
/// about half the cost of computeRneaWorld + rneaVjp: returns tau (data.tau, the value of rnea())
/// and writes w^T d tau/dq, w^T d tau/dv, w^T M (each nv, the values of rneaVjp). It fills
/// the local quantities of rnea() (liMi, v, a_gf; data.f ends as the subtree forces), and oMi
/// in the forces overload, not the world quantities of computeRneaWorld that the frame
/// derivatives read. The forces overload also writes w^T d tau/d f into wdf (dim f). w: nv.
/// (Defined in aba_derivatives.cpp, with the local-frame FD products it shares its sweep with.)
const VectorX& rneaWithVjpLocal(const Model& model,
                                Data& data,
                                ConstVecRef q,
                                ConstVecRef v,
                                ConstVecRef a,
                                ConstVecRef w,
                                Eigen::Ref<VectorX> wdq,
                                Eigen::Ref<VectorX> wdv,
                                Eigen::Ref<VectorX> wda);
const VectorX& rneaWithVjpLocal(const Model& model,
                                Data& data,
                                ConstVecRef q,
                                ConstVecRef v,
                                ConstVecRef a,
                                const std::vector<FrameForce>& forces,
                                ConstVecRef f,
                                ConstVecRef w,
                                Eigen::Ref<VectorX> wdq,
                                Eigen::Ref<VectorX> wdv,
                                Eigen::Ref<VectorX> wda,
                                Eigen::Ref<VectorX> wdf);

/// rneaWithVjpLocal in two steps, for a cotangent w that depends on tau (a torque cost: the
/// inverse-dynamics OCP's beta = L_u + Sbar nu + C_u^T mu): computeRneaLocal returns tau (the
/// value of rnea()) and keeps the local pass (liMi, v, a_gf, c, subtree forces f; oMi with forces);
/// rneaVjpLocalAfterRnea then writes the products of rneaWithVjpLocal at that state (pass the
/// same v, a, forces and f). (Defined in aba_derivatives.cpp.)
const VectorX& computeRneaLocal(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                                ConstVecRef a);
const VectorX& computeRneaLocal(const Model& model,
                                Data& data,
                                ConstVecRef q,
                                ConstVecRef v,
                                ConstVecRef a,
                                const std::vector<FrameForce>& forces,
                                ConstVecRef f);
void rneaVjpLocalAfterRnea(const Model& model,
                           Data& data,
                           ConstVecRef v,
                           ConstVecRef a,
                           ConstVecRef w,
                           Eigen::Ref<VectorX> wdq,
                           Eigen::Ref<VectorX> wdv,
                           Eigen::Ref<VectorX> wda);
void rneaVjpLocalAfterRnea(const Model& model,
                           Data& data,
                           ConstVecRef v,
                           ConstVecRef a,
                           const std::vector<FrameForce>& forces,
                           ConstVecRef f,
                           ConstVecRef w,
                           Eigen::Ref<VectorX> wdq,
                           Eigen::Ref<VectorX> wdv,
                           Eigen::Ref<VectorX> wda,
                           Eigen::Ref<VectorX> wdf);

/// After computeRneaLocal with forces (which fills oMi): the world quantities framePointVjp
/// and the frame values read (ov, oa without gravity, oa_gf, J). The per-dof columns of
/// computeKinematicsWorld are not filled.
void worldMotionsFromLocal(const Model& model, Data& data);

}  // namespace idmpc
