#pragma once

// Derivatives of forward dynamics ddq = FD(q, v, tau, f), from those of inverse dynamics:
// with a = FD(q, v, tau, f), d FD / d x = -M^-1 d ID / d x for x in (q, v, f) and
// d FD / d tau = M^-1 (Carpentier and Mansard, 2018).

#include <vector>

#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// data.ddq_dq, data.ddq_dv, data.Minv (= d ddq / d tau), and data.ddq. q: nq, v, tau: nv.
/// It leaves what aba() leaves (so minvTimesAfterAba and abaVjpAfterAba may follow) and the
/// world pass of computeRneaDerivatives at (q, v, ddq).
void computeAbaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                           ConstVecRef tau);
/// The same with external forces at frames; also d ddq / d f (nv x dim f) into ddq_df.
void computeAbaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                           ConstVecRef tau, const std::vector<FrameForce>& forces, ConstVecRef f,
                           Eigen::Ref<MatrixX> ddq_df);

/// The O(n) vector-Jacobian products of forward dynamics, given the forward dynamics: w^T dFD/dq,
/// w^T dFD/dv and w^T dFD/dtau (= (M^-1 w)^T), through z = M^-1 w and the RNEA products at
/// a = FD, for what a stage of an FD rollout pays on top of its aba() (about 1.5 rnea calls).
/// They read the articulated-body factorisation and the local quantities the last
/// aba(model, data, q, v, tau[, forces, f]) or computeAbaDerivatives() call left in data,
/// without recomputing FD. Precondition (checked: an idmpc::Error otherwise): that call was the
/// last algorithm on data apart from minvTimesAfterAba and abaVjpAfterAba, with the same frame
/// forces as here (pass the same f). w: nv. data.ddq keeps FD; data.minv_w = wdtau = M^-1 w.
void abaVjpAfterAba(const Model& model, Data& data, ConstVecRef w, Eigen::Ref<VectorX> wdq,
                    Eigen::Ref<VectorX> wdv, Eigen::Ref<VectorX> wdtau);
void abaVjpAfterAba(const Model& model, Data& data, const std::vector<FrameForce>& forces,
                    ConstVecRef f, ConstVecRef w, Eigen::Ref<VectorX> wdq, Eigen::Ref<VectorX> wdv,
                    Eigen::Ref<VectorX> wdtau, Eigen::Ref<VectorX> wdf);

}  // namespace idmpc
