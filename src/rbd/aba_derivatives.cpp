#include "idmpc/rbd/aba_derivatives.hpp"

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

void abaVjp(const Model& model,
            Data& data,
            ConstVecRef q,
            ConstVecRef v,
            ConstVecRef tau,
            ConstVecRef w,
            Eigen::Ref<VectorX> wdq,
            Eigen::Ref<VectorX> wdv,
            Eigen::Ref<VectorX> wdtau) {
  wdtau = minvTimes(model, data, q, w);  // z = M^-1 w (M symmetric)
  const VectorX& ddq = aba(model, data, q, v, tau);
  data.tmp_nv = ddq;
  computeRneaWorld(model, data, q, v, data.tmp_nv);
  rneaVjp(model, data, wdtau, wdq, wdv, data.vjp_da);
  wdq = -wdq;
  wdv = -wdv;
  data.ddq = data.tmp_nv;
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
  wdtau = minvTimes(model, data, q, w);
  const VectorX& ddq = aba(model, data, q, v, tau, forces, f);
  data.tmp_nv = ddq;
  computeRneaWorld(model, data, q, v, data.tmp_nv, forces, f);
  rneaVjp(model, data, forces, f, wdtau, wdq, wdv, data.vjp_da, wdf);
  wdq = -wdq;
  wdv = -wdv;
  wdf = -wdf;
  data.ddq = data.tmp_nv;
}

}  // namespace idmpc
