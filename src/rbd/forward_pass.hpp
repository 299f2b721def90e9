#pragma once

// The two forward passes (root to leaves) that the algorithms of src/rbd start with, private to
// src/rbd: one in local body frames and one in the world frame (docs/conventions.md, "Spatial
// algebra"). Each fills the kinematics it is asked for and then hands the body to the
// algorithm's own per-body step (its inertia terms, its per-dof columns). They are templates,
// inlined into every algorithm: no allocation, no virtual or std::function call per body.

#include <vector>

#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/model.hpp"
#include "joint_kernels.hpp"

// GCC leaves the small spatial-algebra functions (SE3::act, actInv, ...) out of line in the
// larger translation units of src/rbd unless the hot sweeps are flattened, which makes them up
// to twice as slow; the kernels below are forced inline into those sweeps.
// The sanitized build (IDMPC_SANITIZE) defines IDMPC_NO_FLATTEN and gets neither attribute:
// flattened and instrumented, these sweeps take GCC minutes each to compile.
#if defined(__GNUC__) && !defined(IDMPC_NO_FLATTEN)
#define IDMPC_FLATTEN __attribute__((flatten))
#define IDMPC_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define IDMPC_FLATTEN
#define IDMPC_ALWAYS_INLINE inline
#endif

namespace idmpc {
namespace kernels {

/// How far a forward pass goes: placements, then velocities, then accelerations.
enum class Order { Position, Velocity, Acceleration };

/// The per-body step of a pass that needs nothing beyond the kinematics.
struct NoStep {
  void operator()(int /*i*/, const Motion& /*vj*/) const {}
};

/// The local-frame forward pass (Featherstone 2008, Table 5.1, first loop). For body i with
/// parent p and X = liMi = X_p,joint X_J(q_i) (joint_kernels.hpp):
///   v_i = X^-1 v_p + vj,   a_i = X^-1 a_p + S_i qdd_i + v_i x vj,   vj = S_i qd_i,
/// with v_0 = 0 and a_0 = -g (kGravity) or 0. It writes liMi, oMi (kWorld), data.v
/// (kOrder >= Velocity) and acc (kOrder == Acceleration: data.a_gf with gravity, data.a
/// without), all in body i's frame, then calls step(i, vj). qd and qdd may be null below the
/// orders that read them.
template <Order kOrder, bool kWorld, bool kGravity, class Step>
IDMPC_ALWAYS_INLINE void localForwardPass(const Model& model, Data& data, const double* q,
                                          const double* qd, const double* qdd,
                                          std::vector<Motion>& acc, Step&& step) {
  const Motion a0(kGravity ? Vec3(-model.gravity) : Vec3(Vec3::Zero()), Vec3::Zero());
  for (int i = 1; i < model.nbodies; ++i) {
    const int p = model.parents[i];
    const JointModel& j = model.joints[i];
    const SE3& X = data.liMi[i] = bodyPlacement(j, model.joint_placements[i], q);
    if constexpr (kWorld) data.oMi[i] = p > 0 ? data.oMi[p] * X : X;
    Motion vj;
    if constexpr (kOrder != Order::Position) {
      vj = jointMotion(j, qd);
      Motion& vi = data.v[i];
      if (p > 0) {
        vi = X.actInv(data.v[p]) + vj;
      } else {
        vi = vj;
      }
      if constexpr (kOrder == Order::Acceleration) {
        if (p > 0) {
          acc[i] = X.actInv(acc[p]) + jointMotion(j, qdd) + vi.cross(vj);
        } else if constexpr (kGravity) {
          acc[i] = X.actInv(a0) + jointMotion(j, qdd);
        } else {
          acc[i] = jointMotion(j, qdd);
        }
      }
    }
    step(i, vj);
  }
}

/// The world motion S_c of dof c of joint j (body placement oMi), at the world origin in world
/// axes: a column of data.J (docs/conventions.md, ReferenceFrame::World).
IDMPC_ALWAYS_INLINE Motion worldColumn(const Model& model, const JointModel& j, const SE3& oMi,
                                       int c) {
  if (j.kind == JointKind::Revolute) {
    const Vec3 w = oMi.R * j.axis;
    return Motion(oMi.p.cross(w), w);
  }
  return oMi.act(Motion(model.motion_subspace.col(c)));
}

/// Column c of a 6 x n matrix = m (linear first), half by half.
IDMPC_ALWAYS_INLINE void setColumn(Matrix6X& M, int c, const Motion& m) {
  M.col(c).head<3>() = m.v;
  M.col(c).tail<3>() = m.w;
}

/// The world-frame forward pass (Carpentier and Mansard 2018, Algorithm 1's forward loop). For
/// body i with parent p: liMi, oMi and the world columns S_c of its dofs (data.J); with
/// kOrder == Acceleration also, with vJ = sum_c S_c qd_c and aJ = sum_c S_c qdd_c,
///   ov_i = ov_p + vJ,   oa_i = oa_p + aJ + ov_i x vJ,   oa_gf_i = oa_i - g,
/// and per dof c the derivative columns of rnea_derivatives.cpp:
///   dVdq_c = D_c = ov_p x S_c,   dAdq_nog_c = A_c = oa_p x S_c + ov_p x D_c,
///   dAdq_c = A_c + (-g, 0) x S_c,   dAdv_c = (ov_i + ov_p) x S_c.
/// Then step(i). qd and qdd may be null for kOrder == Position.
template <Order kOrder, class Step>
IDMPC_ALWAYS_INLINE void worldForwardPass(const Model& model, Data& data, const double* q,
                                          const double* qd, const double* qdd, Step&& step) {
  static_assert(kOrder != Order::Velocity, "the world pass has positions or accelerations");
  const Motion a0(-model.gravity, Vec3::Zero());
  const Motion zero;
  for (int i = 1; i < model.nbodies; ++i) {
    const int p = model.parents[i];
    const JointModel& j = model.joints[i];
    data.liMi[i] = bodyPlacement(j, model.joint_placements[i], q);
    const SE3& oMi = data.oMi[i] = p > 0 ? data.oMi[p] * data.liMi[i] : data.liMi[i];
    if constexpr (kOrder == Order::Position) {
      for (int c = j.idx_v; c < j.idx_v + j.nv; ++c) {
        setColumn(data.J, c, worldColumn(model, j, oMi, c));
      }
    } else {
      const Motion& vp = p > 0 ? data.ov[p] : zero;
      const Motion& ap = p > 0 ? data.oa[p] : zero;
      // The columns stay in registers or in Sj for the second loop: read back from data.J
      // just after their store, a column's angular half straddles two stores (store
      // forwarding fails), and the matrices take them as linear and angular halves.
      Motion Sj[6];  // a joint has at most 6 dofs
      Motion vJ, aJ;
      for (int c = j.idx_v; c < j.idx_v + j.nv; ++c) {
        const Motion& S = Sj[c - j.idx_v] = worldColumn(model, j, oMi, c);
        setColumn(data.J, c, S);
        vJ += S * qd[c];
        aJ += S * qdd[c];
      }
      const Motion vi = vp + vJ;
      const Motion ai = ap + aJ + vi.cross(vJ);
      data.ov[i] = vi;
      data.oa[i] = ai;
      data.oa_gf[i] = ai + a0;
      const Motion vsum = vi + vp;
      for (int c = j.idx_v; c < j.idx_v + j.nv; ++c) {
        const Motion& S = Sj[c - j.idx_v];
        const Motion D = vp.cross(S);
        const Motion A = ap.cross(S) + vp.cross(D);
        setColumn(data.dVdq, c, D);
        setColumn(data.dAdq_nog, c, A);
        // a0 x S with a0 = (-g, 0) is (-g x S_w, 0).
        setColumn(data.dAdq, c, Motion(A.v + a0.v.cross(S.w), A.w));
        setColumn(data.dAdv, c, vsum.cross(S));
      }
    }
    step(i);
  }
}

}  // namespace kernels

namespace detail {

/// data.fext from frame forces (rnea.hpp's layout of f), without the checks of the public
/// frameForcesToBodies: for the algorithms that have just written oMi. Defined in rnea.cpp.
void addFrameForcesToBodies(const Model& model, Data& data, const std::vector<FrameForce>& forces,
                            const double* f);

}  // namespace detail
}  // namespace idmpc
