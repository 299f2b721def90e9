#include "idmpc/rbd/aba_derivatives.hpp"

#include "checks.hpp"
#include "forward_pass.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/minv.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"

// The hot sweeps are flattened (forward_pass.hpp): past a certain size of a translation unit
// GCC stops inlining the small spatial-algebra functions (its unit-growth limit), which about
// doubles their cost. (For the same reason the local-frame ID products live here, not in
// rnea_derivatives.cpp: there they made GCC stop inlining inside the world-frame functions.)

namespace idmpc {
namespace {

// What computeAbaDerivatives leaves (Data::holds): aba()'s pass at (q, v, tau), the world pass
// of computeRneaDerivatives at (q, v, ddq), and the Jacobians of computeMinverse (whose own
// recursions stay in data.minv, so aba()'s factorisation survives them).
constexpr unsigned kAbaDerivativesHolds =
    Data::kPlacements | Data::kVelocities | Data::kAbaFactorisation | Data::kAbaDynamics |
    Data::kJointJacobians | Data::kWorldMotions | Data::kWorldColumns;

// ddq_dq = -M^-1 dtau_dq, ddq_dv = -M^-1 dtau_dv, after the world derivatives at a = ddq.
void abaDerivativesFromRnea(const Model& model, Data& data, ConstVecRef q) {
  computeMinverse(model, data, q);
  data.ddq_dq.noalias() = -data.Minv * data.dtau_dq;
  data.ddq_dv.noalias() = -data.Minv * data.dtau_dv;
  data.ddq = data.tmp_nv;
}

}  // namespace

void computeAbaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                           ConstVecRef tau) {
  const detail::PassTag pass_tag(data, kAbaDerivativesHolds, q);
  detail::checkState(__func__, model, q, v, tau, "tau");
  aba(model, data, q, v, tau);
  data.tmp_nv = data.ddq;
  computeRneaDerivatives(model, data, q, v, data.tmp_nv);
  abaDerivativesFromRnea(model, data, q);
}

void computeAbaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                           ConstVecRef tau, const std::vector<FrameForce>& forces, ConstVecRef f,
                           Eigen::Ref<MatrixX> ddq_df) {
  const detail::PassTag pass_tag(data, kAbaDerivativesHolds |
                                           (forces.empty() ? 0u : Data::kFrameForces), q);
  detail::checkState(__func__, model, q, v, tau, "tau");
  aba(model, data, q, v, tau, forces, f);
  data.tmp_nv = data.ddq;
  // ddq_df first holds d tau / d f = -J^T.
  computeRneaDerivatives(model, data, q, v, data.tmp_nv, forces, f, ddq_df);
  abaDerivativesFromRnea(model, data, q);
  // -M^-1 (d tau / d f), column by column into the same storage.
  for (Eigen::Index k = 0; k < ddq_df.cols(); ++k) {
    data.tmp2_nv.noalias() = -data.Minv * ddq_df.col(k);
    ddq_df.col(k) = data.tmp2_nv;
  }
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
// and in body k's frame v_l = v_k - S_k qd_k, a_l = a_gf_k - S_k qdd_k - c_k (c_k = v_k x S_k qd_k, 0 at the root)
// and sigma_l = sigma_k - S_k z_k (z: the cotangent). beta (B^T sigma summed over the subtree,
// see bodyBetaMoment) and omega (world-aligned point forces: W^T sigma_b = (0, fb x (sigma_v +
// sigma_w x p_b)) in the axes of the contact body b, fb = R_b^T f) are pure moments, carried to
// the parent by liMi.R. For 1-dof joints only the projected component of each cross is formed.
//
// Inverse dynamics (rneaVjp) sums eta_k = sum Y_i sigma_i over the subtree in the sweep; F_k
// are the subtree forces rnea() leaves in data.f. Forward dynamics needs neither sum: after the ABA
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

// The quantities of body k that the products of its joint read (see above), in its frame.
struct BodyTerms {
  Vec3 beta;         // beta_k
  Vec3 omega;        // omega_k (with point forces)
  Force eta, F;      // eta_k and the transmitted force F_k
  Motion vk, vl, al, sl;
  Force veta;        // vl x* eta_k
  bool has_parent;
};

// w^T dtau/dq and w^T dtau/dv of joint j from the terms of its body:
//   Q = vl x* (veta - (0, beta)) - al x* eta - sl x* F + (0, omega),
//   P = (0, beta) - vk x* eta - veta (vl = sl = 0 below the world).
template <bool kPoint>
IDMPC_ALWAYS_INLINE void jointProducts(const JointModel& j, const BodyTerms& t, double* wdq,
                                       double* wdv) {
  if (j.nv == 1) {
    const bool revolute = j.kind == JointKind::Revolute;
    double dq = -projectCross(j, t.al, t.eta);
    double dv = -projectCross(j, t.vk, t.eta);
    if (revolute) dv += j.axis.dot(t.beta);
    if (t.has_parent) {
      dq += projectCross(j, t.vl, t.veta) - projectCross(j, t.sl, t.F);
      if (revolute) dq -= j.axis.dot(t.vl.w.cross(t.beta));
      dv -= revolute ? j.axis.dot(t.veta.n) : j.axis.dot(t.veta.f);
    }
    if constexpr (kPoint) {
      if (revolute) dq += j.axis.dot(t.omega);
    }
    wdq[j.idx_v] = dq;
    wdv[j.idx_v] = dv;
  } else {
    Force Q = -crossDual(t.al, t.eta);
    Force P = Force(Vec3::Zero(), t.beta) - crossDual(t.vk, t.eta);
    if (t.has_parent) {
      Q += crossDual(t.vl, t.veta) - crossDual(t.sl, t.F);
      Q.n -= t.vl.w.cross(t.beta);
      P -= t.veta;
    }
    if constexpr (kPoint) Q.n += t.omega;
    kernels::projectForce(j, Q, wdq);
    kernels::projectForce(j, P, wdv);
  }
}

// The products' backward sweep. kArticulated: after the ABA (F_k = IA a_gf + pA,
// eta_k = IA sigma + pB); otherwise after rnea() (F_k = data.f, eta summed in data.leta, and
// w^T M into wda). kPoint: with the point-force moments of data.lomega.
template <bool kArticulated, bool kPoint>
IDMPC_FLATTEN void localVjpBackward(const Model& model, Data& data, const double* qd,
                                    const double* qdd, const double* z, double* wdq, double* wdv,
                                    double* wda) {
  for (int k = model.nbodies - 1; k > 0; --k) {
    const int p = model.parents[k];
    const JointModel& j = model.joints[k];
    BodyTerms t;
    t.has_parent = p > 0;
    t.vk = data.v[k];
    const Motion& sk = data.lsigma[k];
    // beta_k (a pure moment): the body's own B^T sigma plus the children's sums.
    t.beta = data.lbeta[k] + bodyBetaMoment(model.inertias[k], t.vk, sk);
    if constexpr (kPoint) t.omega = data.lomega[k];
    if constexpr (kArticulated) {
      t.eta = Force(data.Yaba[k] * sk.toVector() + data.pB[k].toVector());
      if (p > 0) t.F = Force(data.Yaba[k] * data.a_gf[k].toVector() + data.pA[k].toVector());
    } else {
      t.eta = data.leta[k] + model.inertias[k] * sk;
      t.F = data.f[k];
      kernels::projectForce(j, t.eta, wda);
    }
    t.al = data.a_gf[k] - kernels::jointMotion(j, qdd);
    if (p > 0) {
      const Motion vj = kernels::jointMotion(j, qd);
      t.al -= t.vk.cross(vj);  // c_k
      t.vl = t.vk - vj;
      t.sl = sk - kernels::jointMotion(j, z);
      t.veta = crossDual(t.vl, t.eta);
    }
    jointProducts<kPoint>(j, t, wdq, wdv);
    if (p > 0) {
      const SE3& X = data.liMi[k];
      data.lbeta[p] += X.R * t.beta;
      if constexpr (!kArticulated) data.leta[p] += X.act(t.eta);
      if constexpr (kPoint) data.lomega[p] += X.R * data.lomega[k];
    }
  }
}

void pointForceMoments(const Model& model, Data& data, const std::vector<FrameForce>& forces,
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

// out = scale J_k sigma per frame force: the world-aligned velocity of the frame origin (Point)
// or the frame's twist in its own axes (Surface) under the body motions sigma.
void frameMotionsOfSigma(const Model& model, const Data& data,
                         const std::vector<FrameForce>& forces, double scale,
                         Eigen::Ref<VectorX> out) {
  int k = 0;
  for (const FrameForce& c : forces) {
    const Frame& fr = model.frames[c.frame];
    if (fr.body == 0) {
      out.segment(k, contactDim(c.type)).setZero();
    } else if (c.type == ContactType::Point) {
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

// sigma_i = J_i w in body axes (the local forward pass of one motion, forward_pass.hpp, on the
// placements rnea() left), with the sums of the products' sweep zeroed.
void sigmaPass(const Model& model, Data& data, ConstVecRef w) {
  for (int i = 1; i < model.nbodies; ++i) {
    const int p = model.parents[i];
    const Motion wj = kernels::jointMotion(model.joints[i], w.data());
    data.lsigma[i] = p > 0 ? data.liMi[i].actInv(data.lsigma[p]) + wj : wj;
    data.leta[i].setZero();
    data.lbeta[i].setZero();
  }
}

// The checks of the products' outputs.
void checkProducts(const char* function, const Model& model, ConstVecRef w, Eigen::Index wdq,
                   Eigen::Index wdv, Eigen::Index wdx, const char* wdx_name) {
  detail::checkSize(function, "w", w.size(), model.nv);
  detail::checkSize(function, "wdq", wdq, model.nv);
  detail::checkSize(function, "wdv", wdv, model.nv);
  detail::checkSize(function, wdx_name, wdx, model.nv);
}

// The checks of the forces overloads of the products.
void checkProductForces(const char* function, const Model& model, const Data& data,
                        const std::vector<FrameForce>& forces, ConstVecRef f, Eigen::Index wdf) {
  detail::checkFrameForces(function, model, forces, f.size());
  detail::checkSize(function, "wdf", wdf, f.size());
  detail::requireSameForces(function, data, !forces.empty());
}

}  // namespace

void rneaVjp(const Model& model, Data& data, ConstVecRef v, ConstVecRef a, ConstVecRef w,
             Eigen::Ref<VectorX> wdq, Eigen::Ref<VectorX> wdv, Eigen::Ref<VectorX> wda) {
  detail::requireHolds(__func__, data, Data::kRneaPass);
  detail::requireSameForces(__func__, data, false);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "a", a.size(), model.nv);
  checkProducts(__func__, model, w, wdq.size(), wdv.size(), wda.size(), "wda");
  sigmaPass(model, data, w);
  localVjpBackward<false, false>(model, data, v.data(), a.data(), w.data(), wdq.data(),
                                 wdv.data(), wda.data());
}

void rneaVjp(const Model& model, Data& data, ConstVecRef v, ConstVecRef a,
             const std::vector<FrameForce>& forces, ConstVecRef f, ConstVecRef w,
             Eigen::Ref<VectorX> wdq, Eigen::Ref<VectorX> wdv, Eigen::Ref<VectorX> wda,
             Eigen::Ref<VectorX> wdf) {
  detail::requireHolds(__func__, data, Data::kRneaPass);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "a", a.size(), model.nv);
  checkProducts(__func__, model, w, wdq.size(), wdv.size(), wda.size(), "wda");
  checkProductForces(__func__, model, data, forces, f, wdf.size());
  sigmaPass(model, data, w);
  pointForceMoments(model, data, forces, f);
  localVjpBackward<false, true>(model, data, v.data(), a.data(), w.data(), wdq.data(),
                                wdv.data(), wda.data());
  // w^T d tau / d f_k = -(J_k w)^T.
  frameMotionsOfSigma(model, data, forces, -1.0, wdf);
}

void worldMotionsFromLocal(const Model& model, Data& data) {
  detail::requireHolds(__func__, data, Data::kPlacements | Data::kVelocities);
  if ((data.holds & (Data::kRneaPass | Data::kAbaDynamics)) == 0) {
    detail::requireHolds(__func__, data, Data::kRneaPass);  // a_gf: rnea() or aba()
  }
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
  data.holds |= Data::kJointJacobians | Data::kWorldMotions;
}

// With a = FD(q, v, tau, f) and z = M^-1 w: w^T dFD/dx = -z^T dID/dx for x in (q, v, f) and
// w^T dFD/dtau = z^T. z comes from the factorisation of the aba pass (minvTimesAfterAba), whose
// forward sweep also leaves sigma; the ID products at a are then the local-frame products above
// with the transmitted forces IA a + pA and IA sigma + pB.
template <bool kPoint>
void abaVjpAfterAbaImpl(const Model& model, Data& data, ConstVecRef w, Eigen::Ref<VectorX> wdq,
                        Eigen::Ref<VectorX> wdv, Eigen::Ref<VectorX> wdtau,
                        const std::vector<FrameForce>* forces, const Eigen::Ref<const VectorX>* f) {
  minvTimesAfterAba(model, data, w);
  for (int i = 1; i < model.nbodies; ++i) data.lbeta[i].setZero();
  if constexpr (kPoint) pointForceMoments(model, data, *forces, *f);
  localVjpBackward<true, kPoint>(model, data, data.aba_v.data(), data.ddq.data(),
                                 data.minv_w.data(), wdq.data(), wdv.data(), nullptr);
  wdq = -wdq;
  wdv = -wdv;
  wdtau = data.minv_w;
}

void abaVjpAfterAba(const Model& model, Data& data, ConstVecRef w, Eigen::Ref<VectorX> wdq,
                    Eigen::Ref<VectorX> wdv, Eigen::Ref<VectorX> wdtau) {
  detail::requireHolds(__func__, data, Data::kAbaFactorisation | Data::kAbaDynamics);
  detail::requireSameForces(__func__, data, false);
  checkProducts(__func__, model, w, wdq.size(), wdv.size(), wdtau.size(), "wdtau");
  abaVjpAfterAbaImpl<false>(model, data, w, wdq, wdv, wdtau, nullptr, nullptr);
}

void abaVjpAfterAba(const Model& model, Data& data, const std::vector<FrameForce>& forces,
                    ConstVecRef f, ConstVecRef w, Eigen::Ref<VectorX> wdq, Eigen::Ref<VectorX> wdv,
                    Eigen::Ref<VectorX> wdtau, Eigen::Ref<VectorX> wdf) {
  detail::requireHolds(__func__, data, Data::kAbaFactorisation | Data::kAbaDynamics);
  checkProducts(__func__, model, w, wdq.size(), wdv.size(), wdtau.size(), "wdtau");
  checkProductForces(__func__, model, data, forces, f, wdf.size());
  abaVjpAfterAbaImpl<true>(model, data, w, wdq, wdv, wdtau, &forces, &f);
  // -z^T d tau / d f_k = (J_k z)^T.
  frameMotionsOfSigma(model, data, forces, 1.0, wdf);
}

}  // namespace idmpc
