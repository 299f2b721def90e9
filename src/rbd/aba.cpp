#include "idmpc/rbd/aba.hpp"

#include "checks.hpp"


#include <Eigen/Cholesky>

#include "idmpc/rbd/rnea.hpp"
#include "joint_kernels.hpp"

// The sweeps are flattened: GCC otherwise leaves the small spatial-algebra functions (SE3::act,
// actInv, ...) out of line in this translation unit, which makes aba about 20% slower.
// The sanitized build (IDMPC_SANITIZE) defines IDMPC_NO_FLATTEN: flattened and instrumented,
// these sweeps take GCC minutes each to compile.
#if defined(__GNUC__) && !defined(IDMPC_NO_FLATTEN)
#define IDMPC_FLATTEN __attribute__((flatten))
#else
#define IDMPC_FLATTEN
#endif

namespace idmpc {
namespace {

// Yp += X^* Ia X^-1: the articulated inertia Ia of a child body, expressed in its parent's frame
// (X = liMi = (R, p), P = [p]x, Ia = [[A, B], [B^T, D]], linear first). Rotating gives
// A' = R A R^T, B' = R B R^T, D' = R D R^T; moving the reference point to the parent origin then
// gives [[A', C], [C^T, D' - B'^T P + P C]] with C = B' - A' P. Row k of -A' P is (p x A'_k)^T
// (A' symmetric) and row k of -B'^T P is (p x B'_k)^T (columns _k).
inline void addArticulatedInertia(const SE3& X, const Mat6& Ia, Mat6& Yp) {
  const Mat3& R = X.R;
  const Vec3& p = X.p;
  Mat3 T, A, B, D;
  T.noalias() = R * Ia.topLeftCorner<3, 3>();
  A.noalias() = T * R.transpose();
  T.noalias() = R * Ia.topRightCorner<3, 3>();
  B.noalias() = T * R.transpose();
  T.noalias() = R * Ia.bottomRightCorner<3, 3>();
  D.noalias() = T * R.transpose();
  Mat3 C = B;
  for (int k = 0; k < 3; ++k) {
    C.row(k) += p.cross(A.col(k)).transpose();
    D.row(k) += p.cross(B.col(k)).transpose();
  }
  for (int k = 0; k < 3; ++k) D.col(k) += p.cross(C.col(k));
  Yp.topLeftCorner<3, 3>() += A;
  Yp.topRightCorner<3, 3>() += C;
  Yp.bottomLeftCorner<3, 3>() += C.transpose();
  Yp.bottomRightCorner<3, 3>() += D;
}

// Featherstone's articulated-body algorithm in local body frames, with the symbols of the book:
// IA (data.Yaba), pA, c, U, D^-1, u. With kExternal the first pass also fills oMi, and the
// frame forces (forces, f) go into data.fext and the bias forces before the second pass. With
// kMinv it also computes z = M^-1 w into data.minv_w by running the two sweeps of
// minvTimesAfterAba inside passes 2 and 3 (bias forces pB, uB, accelerations lsigma): they need
// U and D^-1 of a body as soon as pass 2 has them, and the two chains of dependencies overlap.
template <bool kGravity, bool kExternal, bool kMinv = false>
IDMPC_FLATTEN void abaImpl(const Model& model,
                           Data& data,
                           ConstVecRef q,
                           ConstVecRef v,
                           ConstVecRef tau,
                           const std::vector<FrameForce>* forces = nullptr,
                           const Eigen::Ref<const VectorX>* f = nullptr,
                           const double* w = nullptr) {
  // Pass 1: kinematics, velocity-product terms, rigid-body inertias and bias forces.
  for (int i = 1; i < model.nbodies; ++i) {
    const int p = model.parents[i];
    const JointModel& j = model.joints[i];
    const SE3& liMi = data.liMi[i] =
        kernels::bodyPlacement(j, model.joint_placements[i], q.data());
    if constexpr (kExternal) data.oMi[i] = p > 0 ? data.oMi[p] * liMi : liMi;
    const Motion vj = kernels::jointMotion(j, v.data());
    if (p > 0) {
      data.v[i] = liMi.actInv(data.v[p]) + vj;
      data.c[i] = data.v[i].cross(vj);
    } else {
      data.v[i] = vj;
      data.c[i].setZero();
    }
    const Inertia& Y = model.inertias[i];
    data.Yaba[i] = Y.matrix();
    data.pA[i] = crossDual(data.v[i], Y * data.v[i]);
    if constexpr (kMinv) data.pB[i].setZero();
  }
  if constexpr (kExternal) {
    frameForcesToBodies(model, data, *forces, *f);
    for (int i = 1; i < model.nbodies; ++i) data.pA[i] -= data.fext[i];
  }
  // Pass 2: articulated inertias and bias forces, leaves to root.
  for (int i = model.nbodies - 1; i > 0; --i) {
    const int p = model.parents[i];
    const JointModel& j = model.joints[i];
    const Mat6& IA = data.Yaba[i];
    const Force& pA = data.pA[i];
    if (j.nv == 1) {
      const Vec6 S = model.motion_subspace.col(j.idx_v);
      const Vec6 U = IA * S;
      const double Dinv = 1.0 / S.dot(U);
      const double u = tau[j.idx_v] - S.dot(pA.toVector());
      data.U.col(j.idx_v) = U;
      data.Dinv(0, j.idx_v) = Dinv;
      data.u[j.idx_v] = u;
      double uB = 0.0;
      if constexpr (kMinv) uB = data.uB[j.idx_v] = w[j.idx_v] - S.dot(data.pB[i].toVector());
      if (p > 0) {
        // Ia = IA - U D^-1 U^T.
        const Vec6 UDinv = U * Dinv;
        Mat6 Ia;
        for (int k = 0; k < 6; ++k) Ia.col(k) = IA.col(k) - UDinv * U[k];
        const Vec6 pa = pA.toVector() + Ia * data.c[i].toVector() + UDinv * u;
        addArticulatedInertia(data.liMi[i], Ia, data.Yaba[p]);
        data.pA[p] += data.liMi[i].act(Force(pa));
        if constexpr (kMinv) {
          data.pB[p] += data.liMi[i].act(Force(data.pB[i].toVector() + UDinv * uB));
        }
      }
    } else {
      // Free-flyer: S = I, so U = IA, D = IA, and the articulated inertia passed on is zero.
      const Eigen::Matrix<double, 6, 6> Dinv = IA.llt().solve(Mat6::Identity());
      data.U.middleCols<6>(j.idx_v) = IA;
      data.Dinv.middleCols<6>(j.idx_v) = Dinv;
      data.u.segment<6>(j.idx_v) = tau.segment<6>(j.idx_v) - pA.toVector();
      if constexpr (kMinv) {
        data.uB.segment<6>(j.idx_v) = Eigen::Map<const Vec6>(w + j.idx_v) - data.pB[i].toVector();
      }
      if (p > 0) {
        // pa = pA + U D^-1 u = pA + u = tau_i (in body axes).
        data.pA[p] += data.liMi[i].act(Force(Vec6(tau.segment<6>(j.idx_v))));
        if constexpr (kMinv) {
          data.pB[p] += data.liMi[i].act(Force(Vec6(Eigen::Map<const Vec6>(w + j.idx_v))));
        }
      }
    }
  }
  // Pass 3: accelerations, root to leaves.
  const Motion minus_gravity(kGravity ? Vec3(-model.gravity) : Vec3(Vec3::Zero()), Vec3::Zero());
  for (int i = 1; i < model.nbodies; ++i) {
    const int p = model.parents[i];
    const JointModel& j = model.joints[i];
    Motion& a = data.a_gf[i];
    a = data.liMi[i].actInv(p > 0 ? data.a_gf[p] : minus_gravity) + data.c[i];
    Motion* s = nullptr;
    if constexpr (kMinv) {
      s = &data.lsigma[i];
      if (p > 0) {
        *s = data.liMi[i].actInv(data.lsigma[p]);
      } else {
        s->setZero();
      }
    }
    if (j.nv == 1) {
      const auto U = data.U.col(j.idx_v);
      const double Dinv = data.Dinv(0, j.idx_v);
      const double qdd = Dinv * (data.u[j.idx_v] - U.dot(a.toVector()));
      data.ddq[j.idx_v] = qdd;
      a += kernels::jointMotion(j, data.ddq.data());
      if constexpr (kMinv) {
        data.minv_w[j.idx_v] = Dinv * (data.uB[j.idx_v] - U.dot(s->toVector()));
        *s += kernels::jointMotion(j, data.minv_w.data());
      }
    } else {
      const auto U = data.U.middleCols<6>(j.idx_v);
      const auto Dinv = data.Dinv.middleCols<6>(j.idx_v);
      const Vec6 qdd = Dinv * (data.u.segment<6>(j.idx_v) - U.transpose() * a.toVector());
      data.ddq.segment<6>(j.idx_v) = qdd;
      a += Motion(qdd);
      if constexpr (kMinv) {
        const Vec6 z = Dinv * (data.uB.segment<6>(j.idx_v) - U.transpose() * s->toVector());
        data.minv_w.segment<6>(j.idx_v) = z;
        *s += Motion(z);
      }
    }
  }
}

}  // namespace

const VectorX& aba(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef tau) {
  const detail::PassTag pass_tag(data, Data::Pass::Aba);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "tau", tau.size(), model.nv);
  abaImpl<true, false>(model, data, q, v, tau);
  data.aba_v = v;
  return data.ddq;
}

const VectorX& aba(const Model& model,
                   Data& data,
                   ConstVecRef q,
                   ConstVecRef v,
                   ConstVecRef tau,
                   const std::vector<FrameForce>& forces,
                   ConstVecRef f) {
  const detail::PassTag pass_tag(data, Data::Pass::Aba);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "tau", tau.size(), model.nv);
  abaImpl<true, true>(model, data, q, v, tau, &forces, &f);
  data.aba_v = v;
  return data.ddq;
}

const VectorX& minvTimes(const Model& model, Data& data, ConstVecRef q, ConstVecRef w) {
  const detail::PassTag pass_tag(data, Data::Pass::Aba);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  data.tmp2_nv.setZero();
  abaImpl<false, false>(model, data, q, data.tmp2_nv, w);
  return data.ddq;
}

const VectorX& abaAndMinvTimes(const Model& model,
                               Data& data,
                               ConstVecRef q,
                               ConstVecRef v,
                               ConstVecRef tau,
                               ConstVecRef w) {
  const detail::PassTag pass_tag(data, Data::Pass::Aba);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "tau", tau.size(), model.nv);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  abaImpl<true, false, true>(model, data, q, v, tau, nullptr, nullptr, w.data());
  data.aba_v = v;
  return data.ddq;
}

const VectorX& abaAndMinvTimes(const Model& model,
                               Data& data,
                               ConstVecRef q,
                               ConstVecRef v,
                               ConstVecRef tau,
                               const std::vector<FrameForce>& forces,
                               ConstVecRef f,
                               ConstVecRef w) {
  const detail::PassTag pass_tag(data, Data::Pass::Aba);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "tau", tau.size(), model.nv);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  abaImpl<true, true, true>(model, data, q, v, tau, &forces, &f, w.data());
  data.aba_v = v;
  return data.ddq;
}

// The last two ABA passes with v = 0, no gravity and torques w, on the factorisation (liMi,
// U, D^-1) left by aba(). The bias forces start at zero; without velocity c = 0, so the force a
// joint passes on is pa = pB + U D^-1 u (for a free-flyer, D = U = IA and pa = w). The forward
// sweep's body accelerations are sigma_i = sum over ancestors-or-self of S_j z_j, z = M^-1 w.
// For 1-dof joints both sweeps use Ubar = liMi.act(U) (U in the parent's frame), so that the
// transform of pB or a is not on the chain of dependencies from body to body:
// pB_parent += liMi.act(pB) + Ubar D^-1 u and z = D^-1 (u - Ubar . a_parent).
IDMPC_FLATTEN const VectorX& minvTimesAfterAba(const Model& model, Data& data, ConstVecRef w) {
  detail::checkAfterAba(__func__, data);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  for (int i = 1; i < model.nbodies; ++i) data.pB[i].setZero();
  for (int i = model.nbodies - 1; i > 0; --i) {
    const int p = model.parents[i];
    const JointModel& j = model.joints[i];
    const Force& pB = data.pB[i];
    kernels::projectForce(j, pB, data.uB.data());
    if (j.nv == 1) {
      const double u = data.uB[j.idx_v] = w[j.idx_v] - data.uB[j.idx_v];
      if (p > 0) {
        const Force Ubar = data.liMi[i].act(Force(Vec6(data.U.col(j.idx_v))));
        data.Ubar.col(j.idx_v) = Ubar.toVector();
        data.pB[p] += data.liMi[i].act(pB) + Ubar * (data.Dinv(0, j.idx_v) * u);
      }
    } else {
      data.uB.segment<6>(j.idx_v) = w.segment<6>(j.idx_v) - data.uB.segment<6>(j.idx_v);
      if (p > 0) data.pB[p] += data.liMi[i].act(Force(Vec6(w.segment<6>(j.idx_v))));
    }
  }
  for (int i = 1; i < model.nbodies; ++i) {
    const int p = model.parents[i];
    const JointModel& j = model.joints[i];
    Motion& a = data.lsigma[i];
    if (j.nv == 1) {
      if (p > 0) {
        const Motion& ap = data.lsigma[p];
        data.minv_w[j.idx_v] = data.Dinv(0, j.idx_v) *
                               (data.uB[j.idx_v] - data.Ubar.col(j.idx_v).dot(ap.toVector()));
        a = data.liMi[i].actInv(ap);
      } else {
        data.minv_w[j.idx_v] = data.Dinv(0, j.idx_v) * data.uB[j.idx_v];
        a.setZero();
      }
    } else {
      if (p > 0) {
        a = data.liMi[i].actInv(data.lsigma[p]);
      } else {
        a.setZero();
      }
      data.minv_w.segment<6>(j.idx_v).noalias() =
          data.Dinv.middleCols<6>(j.idx_v) *
          (data.uB.segment<6>(j.idx_v) - data.U.middleCols<6>(j.idx_v).transpose() * a.toVector());
    }
    a += kernels::jointMotion(j, data.minv_w.data());
  }
  return data.minv_w;
}

}  // namespace idmpc
