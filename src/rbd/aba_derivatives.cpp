#include "idmpc/rbd/aba_derivatives.hpp"

#include <cassert>

#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/minv.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"

namespace idmpc {

void computeAbaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                           ConstVecRef tau) {
  aba(model, data, q, v, tau);
  data.tmp_nv = data.ddq;
  computeRneaDerivatives(model, data, q, v, data.tmp_nv);
  computeMinverse(model, data, q);
  data.ddq_dq.noalias() = -data.Minv * data.dtau_dq;
  data.ddq_dv.noalias() = -data.Minv * data.dtau_dv;
  data.ddq = data.tmp_nv;
}

void computeAbaDerivatives(const Model& model,
                           Data& data,
                           ConstVecRef q,
                           ConstVecRef v,
                           ConstVecRef tau,
                           const std::vector<FrameForce>& forces,
                           ConstVecRef f,
                           Eigen::Ref<MatrixX> ddq_df) {
  aba(model, data, q, v, tau, forces, f);
  data.tmp_nv = data.ddq;
  // ddq_df first holds d tau / d f = -J^T.
  computeRneaDerivatives(model, data, q, v, data.tmp_nv, forces, f, ddq_df);
  computeMinverse(model, data, q);
  data.ddq_dq.noalias() = -data.Minv * data.dtau_dq;
  data.ddq_dv.noalias() = -data.Minv * data.dtau_dv;
  // -M^-1 (d tau / d f), column by column into the same storage.
  for (Eigen::Index k = 0; k < ddq_df.cols(); ++k) {
    data.tmp2_nv.noalias() = -data.Minv * ddq_df.col(k);
    ddq_df.col(k) = data.tmp2_nv;
  }
  data.ddq = data.tmp_nv;
}

// With a = FD(q, v, tau, f) and z = M^-1 w: w^T dFD/dx = -z^T dID/dx for x in (q, v, f) and
// w^T dFD/dtau = z^T. z comes from the factorisation of the aba pass (minvTimesAfterAba), whose
// forward sweep also leaves sigma; the ID products at a are then the local-frame products of
// rnea_derivatives.cpp with the transmitted forces IA a + pA and IA sigma + pB.
void abaVjpAfterAba(const Model& model,
                    Data& data,
                    ConstVecRef w,
                    Eigen::Ref<VectorX> wdq,
                    Eigen::Ref<VectorX> wdv,
                    Eigen::Ref<VectorX> wdtau) {
  assert(w.size() == model.nv && wdq.size() == model.nv && wdv.size() == model.nv &&
         wdtau.size() == model.nv);
  minvTimesAfterAba(model, data, w);
  for (int i = 1; i < model.nbodies; ++i) data.lbeta[i].setZero();
  detail::localVjpBackward<true, false>(model, data, data.aba_v.data(), data.ddq.data(),
                                        data.minv_w.data(), wdq.data(), wdv.data(), nullptr,
                                        nullptr);
  wdq = -wdq;
  wdv = -wdv;
  wdtau = data.minv_w;
}

void abaVjpAfterAba(const Model& model,
                    Data& data,
                    const std::vector<FrameForce>& forces,
                    ConstVecRef f,
                    ConstVecRef w,
                    Eigen::Ref<VectorX> wdq,
                    Eigen::Ref<VectorX> wdv,
                    Eigen::Ref<VectorX> wdtau,
                    Eigen::Ref<VectorX> wdf) {
  assert(w.size() == model.nv && wdq.size() == model.nv && wdv.size() == model.nv &&
         wdtau.size() == model.nv && f.size() == totalDim(forces) && wdf.size() == f.size());
  minvTimesAfterAba(model, data, w);
  for (int i = 1; i < model.nbodies; ++i) data.lbeta[i].setZero();
  detail::pointForceMoments(model, data, forces, f);
  detail::localVjpBackward<true, true>(model, data, data.aba_v.data(), data.ddq.data(),
                                       data.minv_w.data(), wdq.data(), wdv.data(), nullptr,
                                       nullptr);
  wdq = -wdq;
  wdv = -wdv;
  wdtau = data.minv_w;
  // -z^T d tau / d f_k = (J_k z)^T.
  detail::frameMotionsOfSigma(model, data, forces, 1.0, wdf);
}

void abaVjp(const Model& model,
            Data& data,
            ConstVecRef q,
            ConstVecRef v,
            ConstVecRef tau,
            ConstVecRef w,
            Eigen::Ref<VectorX> wdq,
            Eigen::Ref<VectorX> wdv,
            Eigen::Ref<VectorX> wdtau) {
  aba(model, data, q, v, tau);
  abaVjpAfterAba(model, data, w, wdq, wdv, wdtau);
}

void abaVjp(const Model& model,
            Data& data,
            ConstVecRef q,
            ConstVecRef v,
            ConstVecRef tau,
            const std::vector<FrameForce>& forces,
            ConstVecRef f,
            ConstVecRef w,
            Eigen::Ref<VectorX> wdq,
            Eigen::Ref<VectorX> wdv,
            Eigen::Ref<VectorX> wdtau,
            Eigen::Ref<VectorX> wdf) {
  aba(model, data, q, v, tau, forces, f);
  abaVjpAfterAba(model, data, forces, f, w, wdq, wdv, wdtau, wdf);
}

}  // namespace idmpc
