#include "idmpc/rbd/aba.hpp"

#include <Eigen/Cholesky>

#include "checks.hpp"
#include "forward_pass.hpp"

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

// Featherstone's articulated-body algorithm (Featherstone 2008, Table 7.1) in local body
// frames, with the symbols of the book: IA (data.Yaba), pA, c, U, D^-1, u.
// Pass 1: the forward pass (forward_pass.hpp) with the velocity-product terms c_i = v_i x vj,
// the rigid-body inertias and the bias forces.
template <bool kExternal>
IDMPC_ALWAYS_INLINE void abaForwardVelocities(const Model& model, Data& data, ConstVecRef q,
                                              ConstVecRef v) {
  kernels::localForwardPass<kernels::Order::Velocity, kExternal, false>(
      model, data, q.data(), v.data(), nullptr, data.a_gf, [&](int i, const Motion& vj) {
        const Motion& vi = data.v[i];
        if (model.parents[i] > 0) {
          data.c[i] = vi.cross(vj);
        } else {
          data.c[i].setZero();
        }
        const Inertia& Y = model.inertias[i];
        data.Yaba[i] = Y.matrix();
        data.pA[i] = crossDual(vi, Y * vi);
      });
}

// Pass 2: articulated inertias and bias forces, leaves to root.
void abaBackwardPass(const Model& model, Data& data, ConstVecRef tau) {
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
      if (p > 0) {
        // Ia = IA - U D^-1 U^T.
        const Vec6 UDinv = U * Dinv;
        Mat6 Ia;
        for (int k = 0; k < 6; ++k) Ia.col(k) = IA.col(k) - UDinv * U[k];
        const Vec6 pa = pA.toVector() + Ia * data.c[i].toVector() + UDinv * u;
        addArticulatedInertia(data.liMi[i], Ia, data.Yaba[p]);
        data.pA[p] += data.liMi[i].act(Force(pa));
      }
    } else {
      // Free-flyer: S = I, so U = IA, D = IA, and the articulated inertia passed on is zero.
      const Eigen::Matrix<double, 6, 6> Dinv = IA.llt().solve(Mat6::Identity());
      data.U.middleCols<6>(j.idx_v) = IA;
      data.Dinv.middleCols<6>(j.idx_v) = Dinv;
      data.u.segment<6>(j.idx_v) = tau.segment<6>(j.idx_v) - pA.toVector();
      if (p > 0) {
        // pa = pA + U D^-1 u = pA + u = tau_i (in body axes).
        data.pA[p] += data.liMi[i].act(Force(Vec6(tau.segment<6>(j.idx_v))));
      }
    }
  }
}

// Pass 3: accelerations, root to leaves.
template <bool kGravity>
void abaAccelerations(const Model& model, Data& data) {
  const Motion minus_gravity(kGravity ? Vec3(-model.gravity) : Vec3(Vec3::Zero()), Vec3::Zero());
  for (int i = 1; i < model.nbodies; ++i) {
    const int p = model.parents[i];
    const JointModel& j = model.joints[i];
    Motion& a = data.a_gf[i];
    a = data.liMi[i].actInv(p > 0 ? data.a_gf[p] : minus_gravity) + data.c[i];
    if (j.nv == 1) {
      const auto U = data.U.col(j.idx_v);
      const double qdd = data.Dinv(0, j.idx_v) * (data.u[j.idx_v] - U.dot(a.toVector()));
      data.ddq[j.idx_v] = qdd;
      a += kernels::jointMotion(j, data.ddq.data());
    } else {
      const auto U = data.U.middleCols<6>(j.idx_v);
      const auto Dinv = data.Dinv.middleCols<6>(j.idx_v);
      const Vec6 qdd = Dinv * (data.u.segment<6>(j.idx_v) - U.transpose() * a.toVector());
      data.ddq.segment<6>(j.idx_v) = qdd;
      a += Motion(qdd);
    }
  }
}

// The three passes. With kExternal the first pass also fills oMi, and the frame forces
// (forces, f) go into data.fext and the bias forces before the second pass.
template <bool kGravity, bool kExternal>
IDMPC_FLATTEN void abaImpl(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                           ConstVecRef tau, const std::vector<FrameForce>* forces = nullptr,
                           const double* f = nullptr) {
  abaForwardVelocities<kExternal>(model, data, q, v);
  if constexpr (kExternal) {
    detail::addFrameForcesToBodies(model, data, *forces, f);
    for (int i = 1; i < model.nbodies; ++i) data.pA[i] -= data.fext[i];
  }
  abaBackwardPass(model, data, tau);
  abaAccelerations<kGravity>(model, data);
}

// What aba() leaves (Data::holds).
constexpr unsigned kAbaHolds = Data::kVelocities | Data::kAbaFactorisation | Data::kAbaDynamics;

}  // namespace

const VectorX& aba(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef tau) {
  const detail::PassTag pass_tag(data, kAbaHolds, q);
  detail::checkState(__func__, model, q, v, tau, "tau");
  abaImpl<true, false>(model, data, q, v, tau);
  data.aba_v = v;
  return data.ddq;
}

const VectorX& aba(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef tau,
                   const std::vector<FrameForce>& forces, ConstVecRef f) {
  const detail::PassTag pass_tag(
      data, kAbaHolds | Data::kPlacements | (forces.empty() ? 0u : Data::kFrameForces), q);
  detail::checkState(__func__, model, q, v, tau, "tau");
  detail::checkFrameForces(__func__, model, forces, f.size());
  abaImpl<true, true>(model, data, q, v, tau, &forces, f.data());
  data.aba_v = v;
  return data.ddq;
}

const VectorX& minvTimes(const Model& model, Data& data, ConstVecRef q, ConstVecRef w) {
  const detail::PassTag pass_tag(data, Data::kAbaFactorisation, q);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkRootQuaternion(__func__, model, q);
  detail::checkSize(__func__, "w", w.size(), model.nv);
  data.tmp2_nv.setZero();
  abaImpl<false, false>(model, data, q, data.tmp2_nv, w);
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
  detail::requireHolds(__func__, data, Data::kAbaFactorisation);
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
