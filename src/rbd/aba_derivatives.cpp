#include "idmpc/rbd/aba_derivatives.hpp"

#include "checks.hpp"


#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/minv.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"
#include "joint_kernels.hpp"

// The hot sweeps are flattened: past a certain size of a translation unit GCC stops inlining
// the small spatial-algebra functions (its unit-growth limit), which about doubles their cost.
// (For the same reason the local-frame ID products live here, not in rnea_derivatives.cpp: there
// they made GCC stop inlining inside the world-frame functions.)
// The sanitized build (IDMPC_SANITIZE) defines IDMPC_NO_FLATTEN: flattened and instrumented,
// these sweeps take GCC minutes each to compile.
#if defined(__GNUC__) && !defined(IDMPC_NO_FLATTEN)
#define IDMPC_FLATTEN __attribute__((flatten))
#else
#define IDMPC_FLATTEN
#endif

namespace idmpc {

void computeAbaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                           ConstVecRef tau) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "tau", tau.size(), model.nv);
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
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "tau", tau.size(), model.nv);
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

// ---------------------------------------------------------------------------------------------
// The products of rneaVjp (see the derivation atop rnea_derivatives.cpp) in local body frames.
// Per column c of joint k, l = parent(k):
//   w^T dtau/dq_c = eta_k . A_c + beta_k . D_c + omega_k . S_c + sigma_l . (S_c x* F_k),
//   w^T dtau/dv_c = eta_k . E_c + beta_k . S_c,  w^T dtau/da_c = eta_k . S_c,
// with D_c = v_l x S_c, A_c = a_l x S_c + v_l x D_c, E_c = (v_k + v_l) x S_c. Every term pairs a
// force with a motion, so it may be evaluated with all quantities of body k in body k's frame,
// where S_c is the constant joint column. Moving the crosses onto the force side,
// f . (m x n) = -(m x* f) . n, leaves one projection S_c^T per joint:
//   w^T dtau/dq_c = S_c^T Q_k,  Q_k = v_l x* (v_l x* eta_k - beta_k) - a_l x* eta_k
//                                     - sigma_l x* F_k + omega_k,
//   w^T dtau/dv_c = S_c^T P_k,  P_k = beta_k - (v_k + v_l) x* eta_k,
// and in body k's frame v_l = v_k - S_k qd_k, a_l = a_gf_k - S_k qdd_k - c_k (c_k = v_k x S_k qd_k)
// and sigma_l = sigma_k - S_k z_k (z: the cotangent). beta (B^T sigma summed over the subtree,
// see bodyBetaMoment) and omega (world-aligned point forces: W^T sigma_b = (0, fb x (sigma_v +
// sigma_w x p_b)) in the axes of the contact body b, fb = R_b^T f) are pure moments, carried to
// the parent by liMi.R. For 1-dof joints only the projected component of each cross is formed.
//
// Inverse dynamics (rneaWithVjpLocal) sums eta_k = sum Y_i sigma_i and F_k (the RNEA subtree
// forces) over the subtree in the same sweep. Forward dynamics needs neither sum: after the ABA
// the force a joint transmits to its subtree is IA a + pA, so F_k = IA_k a_gf_k + pA_k, and
// eta_k = IA_k sigma_k + pB_k, because sigma is the body acceleration of qdd = z = M^-1 w at
// v = 0 without gravity, whose transmitted forces are the subtree sums of Y_i sigma_i
// (minvTimesAfterAba leaves sigma in lsigma and its bias forces in pB).

namespace {

// B^T sigma = v x* (Y sigma) - Y (v x sigma) - sigma x* (Y v) of one body. Its linear part
// vanishes (expand with Y = (m, h, I) and use the Jacobi identity), leaving the moment
// 2 (s_v x (h x v_w) + v_v x (m s_v - h x s_w)) + v_w x (I s_w) - I (v_w x s_w) - s_w x (I v_w).
inline Vec3 bodyBetaMoment(const Inertia& Y, const Motion& v, const Motion& s) {
  const Vec3 Ys_f = Y.m * s.v - Y.h.cross(s.w);
  return 2.0 * (s.v.cross(Y.h.cross(v.w)) + v.v.cross(Ys_f)) + v.w.cross(Y.I * s.w) -
         Y.I * v.w.cross(s.w) - s.w.cross(Y.I * v.w);
}

// S^T (m x* f) for a 1-dof joint: a . (m_w x f_n + m_v x f_f) (revolute) or a . (m_w x f_f).
inline double projectCross(const JointModel& j, const Motion& m, const Force& f) {
  if (j.kind == JointKind::Revolute) return j.axis.dot(m.w.cross(f.n) + m.v.cross(f.f));
  return j.axis.dot(m.w.cross(f.f));
}

// kSummed: data.f already holds the RNEA subtree forces and data.tau the torques (a
// computeRneaLocal pass came first), so the sweep only forms the products.
template <bool kArticulated, bool kPoint, bool kSummed = false>
IDMPC_FLATTEN void localVjpBackward(const Model& model,
                                    Data& data,
                                    const double* qd,
                                    const double* qdd,
                                    const double* z,
                                    double* wdq,
                                    double* wdv,
                                    double* wda,
                                    double* tau) {
  for (int k = model.nbodies - 1; k > 0; --k) {
    const int p = model.parents[k];
    const JointModel& j = model.joints[k];
    const Motion& vk = data.v[k];
    const Motion& sk = data.lsigma[k];
    const Inertia& Y = model.inertias[k];
    // beta_k (a pure moment): the body's own B^T sigma plus the children's sums.
    const Vec3 beta = data.lbeta[k] + bodyBetaMoment(Y, vk, sk);
    Force eta, F;
    if constexpr (kArticulated) {
      eta = Force(data.Yaba[k] * sk.toVector() + data.pB[k].toVector());
      if (p > 0) F = Force(data.Yaba[k] * data.a_gf[k].toVector() + data.pA[k].toVector());
    } else {
      eta = data.leta[k] + Y * sk;
      F = data.f[k];
      if constexpr (!kSummed) kernels::projectForce(j, F, tau);
      kernels::projectForce(j, eta, wda);
    }
    const Motion al = data.a_gf[k] - kernels::jointMotion(j, qdd) - data.c[k];
    Motion vl, sl;
    Force veta;
    if (p > 0) {
      vl = vk - kernels::jointMotion(j, qd);
      sl = sk - kernels::jointMotion(j, z);
      veta = crossDual(vl, eta);
    }
    // Q = vl x* (veta - (0, beta)) - al x* eta - sl x* F + (0, omega),
    // P = (0, beta) - vk x* eta - veta (vl = sl = 0 below the world).
    if (j.nv == 1) {
      const bool revolute = j.kind == JointKind::Revolute;
      double dq = -projectCross(j, al, eta);
      double dv = -projectCross(j, vk, eta);
      if (revolute) dv += j.axis.dot(beta);
      if (p > 0) {
        dq += projectCross(j, vl, veta) - projectCross(j, sl, F);
        if (revolute) dq -= j.axis.dot(vl.w.cross(beta));
        dv -= revolute ? j.axis.dot(veta.n) : j.axis.dot(veta.f);
      }
      if constexpr (kPoint) {
        if (revolute) dq += j.axis.dot(data.lomega[k]);
      }
      wdq[j.idx_v] = dq;
      wdv[j.idx_v] = dv;
    } else {
      Force Q = -crossDual(al, eta);
      Force P = Force(Vec3::Zero(), beta) - crossDual(vk, eta);
      if (p > 0) {
        Q += crossDual(vl, veta) - crossDual(sl, F);
        Q.n -= vl.w.cross(beta);
        P -= veta;
      }
      if constexpr (kPoint) Q.n += data.lomega[k];
      kernels::projectForce(j, Q, wdq);
      kernels::projectForce(j, P, wdv);
    }
    if (p > 0) {
      const SE3& X = data.liMi[k];
      data.lbeta[p] += X.R * beta;
      if constexpr (!kArticulated) {
        data.leta[p] += X.act(eta);
        if constexpr (!kSummed) data.f[p] += X.act(F);
      }
      if constexpr (kPoint) data.lomega[p] += X.R * data.lomega[k];
    }
  }
}

void pointForceMoments(const Model& model,
                       Data& data,
                       const std::vector<FrameForce>& forces,
                       ConstVecRef f) {
  for (int i = 0; i < model.nbodies; ++i) data.lomega[i].setZero();
  int k = 0;
  for (const FrameForce& c : forces) {
    if (c.type == ContactType::Point) {
      const Frame& fr = model.frames[c.frame];
      if (fr.body > 0) {
        const Vec3 fb = data.oMi[fr.body].R.transpose() * f.segment<3>(k);
        const Motion& s = data.lsigma[fr.body];
        data.lomega[fr.body] += fb.cross(s.v + s.w.cross(fr.placement.p));
      }
    }
    k += contactDim(c.type);
  }
}

void frameMotionsOfSigma(const Model& model,
                         const Data& data,
                         const std::vector<FrameForce>& forces,
                         double scale,
                         Eigen::Ref<VectorX> out) {
  int k = 0;
  for (const FrameForce& c : forces) {
    const Frame& fr = model.frames[c.frame];
    if (fr.body == 0) {
      out.segment(k, contactDim(c.type)).setZero();
    } else if (c.type == ContactType::Point) {
      // The world-aligned velocity of the frame origin under sigma.
      const Motion& s = data.lsigma[fr.body];
      out.segment<3>(k) = scale * (data.oMi[fr.body].R * (s.v + s.w.cross(fr.placement.p)));
    } else {
      const Motion sf = fr.placement.actInv(data.lsigma[fr.body]);
      out.segment<3>(k) = scale * sf.v;
      out.segment<3>(k + 3) = scale * sf.w;
    }
    k += contactDim(c.type);
  }
}

// The RNEA forward pass in local frames (rnea's, plus c_i = v_i x S_i qd_i and sigma_i), with
// the sums of the backward pass zeroed. With kWorld it also fills oMi.
template <bool kWorld, bool kSigma = true>
IDMPC_FLATTEN void localForwardPass(
    const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef a, ConstVecRef w) {
  const Motion minus_gravity(-model.gravity, Vec3::Zero());
  for (int i = 1; i < model.nbodies; ++i) {
    const int p = model.parents[i];
    const JointModel& j = model.joints[i];
    const SE3& liMi = data.liMi[i] =
        kernels::bodyPlacement(j, model.joint_placements[i], q.data());
    if constexpr (kWorld) data.oMi[i] = p > 0 ? data.oMi[p] * liMi : liMi;
    const Motion vj = kernels::jointMotion(j, v.data());
    Motion& vi = data.v[i];
    Motion& ai = data.a_gf[i];
    Motion& si = data.lsigma[i];
    if (p > 0) {
      vi = liMi.actInv(data.v[p]) + vj;
      data.c[i] = vi.cross(vj);
      ai = liMi.actInv(data.a_gf[p]) + kernels::jointMotion(j, a.data()) + data.c[i];
      if constexpr (kSigma) si = liMi.actInv(data.lsigma[p]) + kernels::jointMotion(j, w.data());
    } else {
      vi = vj;
      data.c[i].setZero();
      ai = liMi.actInv(minus_gravity) + kernels::jointMotion(j, a.data());
      if constexpr (kSigma) si = kernels::jointMotion(j, w.data());
    }
    const Inertia& Y = model.inertias[i];
    data.f[i] = Y * ai + crossDual(vi, Y * vi);
    data.leta[i].setZero();
    data.lbeta[i].setZero();
  }
}

}  // namespace

const VectorX& rneaWithVjpLocal(const Model& model,
                                Data& data,
                                ConstVecRef q,
                                ConstVecRef v,
                                ConstVecRef a,
                                ConstVecRef w,
                                Eigen::Ref<VectorX> wdq,
                                Eigen::Ref<VectorX> wdv,
                                Eigen::Ref<VectorX> wda) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "a", a.size(), model.nv);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  localForwardPass<false>(model, data, q, v, a, w);
  localVjpBackward<false, false>(model, data, v.data(), a.data(), w.data(), wdq.data(),
                                 wdv.data(), wda.data(), data.tau.data());
  return data.tau;
}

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
                                Eigen::Ref<VectorX> wdf) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "a", a.size(), model.nv);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  detail::checkSize(__func__, "f", f.size(), totalDim(forces));
  detail::checkSize(__func__, "wdf", wdf.size(), f.size());
  localForwardPass<true>(model, data, q, v, a, w);
  frameForcesToBodies(model, data, forces, f);
  for (int i = 1; i < model.nbodies; ++i) data.f[i] -= data.fext[i];
  pointForceMoments(model, data, forces, f);
  localVjpBackward<false, true>(model, data, v.data(), a.data(), w.data(), wdq.data(),
                                wdv.data(), wda.data(), data.tau.data());
  // w^T d tau / d f_k = -(J_k w)^T.
  frameMotionsOfSigma(model, data, forces, -1.0, wdf);
  return data.tau;
}

namespace {

// RNEA in local frames for rneaVjpLocalAfterRnea: the forward pass without sigma, then the
// subtree forces and torques.
template <bool kForces>
void rneaLocalPass(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef a,
                   const std::vector<FrameForce>* forces, const Eigen::Ref<const VectorX>* f) {
  localForwardPass<kForces, false>(model, data, q, v, a, v);
  if constexpr (kForces) {
    frameForcesToBodies(model, data, *forces, *f);
    for (int i = 1; i < model.nbodies; ++i) data.f[i] -= data.fext[i];
  }
  for (int k = model.nbodies - 1; k > 0; --k) {
    const JointModel& j = model.joints[k];
    kernels::projectForce(j, data.f[k], data.tau.data());
    const int p = model.parents[k];
    if (p > 0) data.f[p] += data.liMi[k].act(data.f[k]);
  }
}

// sigma_i = J_i w in body axes, with the sums of the products' sweep zeroed.
void sigmaPass(const Model& model, Data& data, ConstVecRef w) {
  for (int i = 1; i < model.nbodies; ++i) {
    const int p = model.parents[i];
    const JointModel& j = model.joints[i];
    const Motion wj = kernels::jointMotion(j, w.data());
    data.lsigma[i] = p > 0 ? data.liMi[i].actInv(data.lsigma[p]) + wj : wj;
    data.leta[i].setZero();
    data.lbeta[i].setZero();
  }
}

}  // namespace

const VectorX& computeRneaLocal(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                                ConstVecRef a) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "a", a.size(), model.nv);
  rneaLocalPass<false>(model, data, q, v, a, nullptr, nullptr);
  return data.tau;
}

const VectorX& computeRneaLocal(const Model& model,
                                Data& data,
                                ConstVecRef q,
                                ConstVecRef v,
                                ConstVecRef a,
                                const std::vector<FrameForce>& forces,
                                ConstVecRef f) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "a", a.size(), model.nv);
  detail::checkSize(__func__, "f", f.size(), totalDim(forces));
  rneaLocalPass<true>(model, data, q, v, a, &forces, &f);
  return data.tau;
}

void rneaVjpLocalAfterRnea(const Model& model,
                           Data& data,
                           ConstVecRef v,
                           ConstVecRef a,
                           ConstVecRef w,
                           Eigen::Ref<VectorX> wdq,
                           Eigen::Ref<VectorX> wdv,
                           Eigen::Ref<VectorX> wda) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  detail::checkSize(__func__, "wdq", wdq.size(), model.nv);
  detail::checkSize(__func__, "wdv", wdv.size(), model.nv);
  detail::checkSize(__func__, "wda", wda.size(), model.nv);
  sigmaPass(model, data, w);
  localVjpBackward<false, false, true>(model, data, v.data(), a.data(), w.data(), wdq.data(),
                                       wdv.data(), wda.data(), nullptr);
}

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
                           Eigen::Ref<VectorX> wdf) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  detail::checkSize(__func__, "wdf", wdf.size(), totalDim(forces));
  sigmaPass(model, data, w);
  pointForceMoments(model, data, forces, f);
  localVjpBackward<false, true, true>(model, data, v.data(), a.data(), w.data(), wdq.data(),
                                      wdv.data(), wda.data(), nullptr);
  frameMotionsOfSigma(model, data, forces, -1.0, wdf);
}

void worldMotionsFromLocal(const Model& model, Data& data) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  const Motion a0(-model.gravity, Vec3::Zero());
  for (int i = 1; i < model.nbodies; ++i) {
    const SE3& oMi = data.oMi[i];
    const JointModel& j = model.joints[i];
    data.ov[i] = oMi.act(data.v[i]);
    data.oa_gf[i] = oMi.act(data.a_gf[i]);
    data.oa[i] = data.oa_gf[i] - a0;
    for (int c = j.idx_v; c < j.idx_v + j.nv; ++c) {
      data.J.col(c) = oMi.act(Motion(model.motion_subspace.col(c))).toVector();
    }
  }
}

// With a = FD(q, v, tau, f) and z = M^-1 w: w^T dFD/dx = -z^T dID/dx for x in (q, v, f) and
// w^T dFD/dtau = z^T. z comes from the factorisation of the aba pass (minvTimesAfterAba), whose
// forward sweep also leaves sigma; the ID products at a are then the local-frame products above
// with the transmitted forces IA a + pA and IA sigma + pB.
void abaVjpAfterAba(const Model& model,
                    Data& data,
                    ConstVecRef w,
                    Eigen::Ref<VectorX> wdq,
                    Eigen::Ref<VectorX> wdv,
                    Eigen::Ref<VectorX> wdtau) {
  detail::checkAfterAba(__func__, data);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  detail::checkSize(__func__, "wdq", wdq.size(), model.nv);
  detail::checkSize(__func__, "wdv", wdv.size(), model.nv);
  detail::checkSize(__func__, "wdtau", wdtau.size(), model.nv);
  minvTimesAfterAba(model, data, w);
  for (int i = 1; i < model.nbodies; ++i) data.lbeta[i].setZero();
  localVjpBackward<true, false>(model, data, data.aba_v.data(), data.ddq.data(),
                                data.minv_w.data(), wdq.data(), wdv.data(), nullptr, nullptr);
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
  detail::checkAfterAba(__func__, data);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  detail::checkSize(__func__, "wdq", wdq.size(), model.nv);
  detail::checkSize(__func__, "wdv", wdv.size(), model.nv);
  detail::checkSize(__func__, "wdtau", wdtau.size(), model.nv);
  detail::checkSize(__func__, "f", f.size(), totalDim(forces));
  detail::checkSize(__func__, "wdf", wdf.size(), f.size());
  minvTimesAfterAba(model, data, w);
  for (int i = 1; i < model.nbodies; ++i) data.lbeta[i].setZero();
  pointForceMoments(model, data, forces, f);
  localVjpBackward<true, true>(model, data, data.aba_v.data(), data.ddq.data(),
                               data.minv_w.data(), wdq.data(), wdv.data(), nullptr, nullptr);
  wdq = -wdq;
  wdv = -wdv;
  wdtau = data.minv_w;
  // -z^T d tau / d f_k = (J_k z)^T.
  frameMotionsOfSigma(model, data, forces, 1.0, wdf);
}

// abaVjpAfterAba with the M^-1 w sweeps run inside the ABA passes (abaAndMinvTimes).
void abaVjp(const Model& model,
            Data& data,
            ConstVecRef q,
            ConstVecRef v,
            ConstVecRef tau,
            ConstVecRef w,
            Eigen::Ref<VectorX> wdq,
            Eigen::Ref<VectorX> wdv,
            Eigen::Ref<VectorX> wdtau) {
  const detail::PassTag pass_tag(data, Data::Pass::Aba);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  detail::checkSize(__func__, "wdq", wdq.size(), model.nv);
  detail::checkSize(__func__, "wdv", wdv.size(), model.nv);
  detail::checkSize(__func__, "wdtau", wdtau.size(), model.nv);
  abaAndMinvTimes(model, data, q, v, tau, w);
  for (int i = 1; i < model.nbodies; ++i) data.lbeta[i].setZero();
  localVjpBackward<true, false>(model, data, data.aba_v.data(), data.ddq.data(),
                                data.minv_w.data(), wdq.data(), wdv.data(), nullptr, nullptr);
  wdq = -wdq;
  wdv = -wdv;
  wdtau = data.minv_w;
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
  const detail::PassTag pass_tag(data, Data::Pass::Aba);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  detail::checkSize(__func__, "wdq", wdq.size(), model.nv);
  detail::checkSize(__func__, "wdv", wdv.size(), model.nv);
  detail::checkSize(__func__, "wdtau", wdtau.size(), model.nv);
  detail::checkSize(__func__, "f", f.size(), totalDim(forces));
  detail::checkSize(__func__, "wdf", wdf.size(), f.size());
  abaAndMinvTimes(model, data, q, v, tau, forces, f, w);
  for (int i = 1; i < model.nbodies; ++i) data.lbeta[i].setZero();
  pointForceMoments(model, data, forces, f);
  localVjpBackward<true, true>(model, data, data.aba_v.data(), data.ddq.data(),
                               data.minv_w.data(), wdq.data(), wdv.data(), nullptr, nullptr);
  wdq = -wdq;
  wdv = -wdv;
  wdtau = data.minv_w;
  frameMotionsOfSigma(model, data, forces, 1.0, wdf);
}

}  // namespace idmpc
