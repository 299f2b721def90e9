#include "idmpc/rbd/rnea_derivatives.hpp"

#include "checks.hpp"
#include "forward_pass.hpp"

namespace idmpc {
namespace {

// Notation (world frame, spatial at the world origin): S_c the motion subspace column c of
// joint k = joint(c), lambda = parent(k), v, a (a_gf with gravity) body velocities and
// accelerations, Y body inertias, h = Y v, F subtree forces. Perturbing q_c moves every body
// below k rigidly by S_c, which gives for every body i below k
//   dv_i/dq_c = S_c x v_i + D_c,            D_c = v_lambda x S_c
//   da_i/dq_c = S_c x a_i + D_c x v_i + A_c, A_c = a_lambda x S_c + v_lambda x D_c
//   dv_i/dqd_c = S_c,  da_i/dqd_c = E_c - v_i x S_c,  E_c = (v_k + v_lambda) x S_c
//   df_i/dq_c = S_c x* f_i + Y_i A_c + B_i D_c,  df_i/dqd_c = Y_i E_c + B_i S_c,
//   B_i = v_i x* Y_i - Y_i v_i x + [ . x* h_i ].
// With tau_j = S_j^T F_j and d S_j/d q_c = S_c x S_j, the S_c x* F_j terms cancel for rows j
// below k, leaving composite sums (Ycrb, Bc) for those rows; rows above k see the whole
// column force Phi_c = Ycrb_k A_c + Bc_k D_c + S_c x* F_k. A world-aligned point force f at
// p adds the correction W S_c, W S_c = (w_c x f, p x (w_c x f)), because it does not rotate.

inline Vec6 vec(const Motion& m) { return m.toVector(); }
inline Vec6 vec(const Force& f) { return f.toVector(); }

// The matrix of D -> D x* h (linear first).
Mat6 forceCrossOfMomentum(const Force& h) {
  Mat6 M = Mat6::Zero();
  M.topRightCorner<3, 3>() = -skew(h.f);
  M.bottomLeftCorner<3, 3>() = -skew(h.f);
  M.bottomRightCorner<3, 3>() = -skew(h.n);
  return M;
}

// The world forward pass (forward_pass.hpp) with the body inertias, momenta and forces, the
// external forces, and the subtree forces and torques of the backward pass.
template <bool kExternal>
void worldPass(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef a,
               const std::vector<FrameForce>* forces, const double* f) {
  kernels::worldForwardPass<kernels::Order::Acceleration>(
      model, data, q.data(), v.data(), a.data(), [&](int i) {
        const Inertia& Y = data.oY[i] = model.inertias[i].transformedBy(data.oMi[i]);
        data.oh[i] = Y * data.ov[i];
        data.oF[i] = Y * data.oa_gf[i] + crossDual(data.ov[i], data.oh[i]);
      });
  if constexpr (kExternal) {
    for (int i = 0; i < model.nbodies; ++i) data.ofext[i].setZero();
    int k = 0;
    for (const FrameForce& c : *forces) {
      const Frame& fr = model.frames[c.frame];
      const SE3 oMf = data.oMi[fr.body] * fr.placement;
      const Eigen::Map<const Vec3> f_lin(f + k);
      Force fe;
      if (c.type == ContactType::Point) {
        fe = Force(f_lin, oMf.p.cross(f_lin));
        k += 3;
      } else {
        fe = oMf.act(Force(f_lin, Eigen::Map<const Vec3>(f + k + 3)));
        k += 6;
      }
      data.ofext[fr.body] += fe;
      data.oF[fr.body] -= fe;
    }
  }
  for (int i = model.nbodies - 1; i > 0; --i) {
    const JointModel& j = model.joints[i];
    data.tau.segment(j.idx_v, j.nv).noalias() =
        data.J.middleCols(j.idx_v, j.nv).transpose() * vec(data.oF[i]);
    const int p = model.parents[i];
    if (p > 0) data.oF[p] += data.oF[i];
  }
}

// The point-force corrections W_e (see above), added to oWc of each contact's body.
void pointForceCorrections(const Model& model, Data& data, const std::vector<FrameForce>& forces,
                           ConstVecRef f) {
  int k = 0;
  for (const FrameForce& c : forces) {
    if (c.type != ContactType::Point) {
      k += 6;
      continue;
    }
    const Frame& fr = model.frames[c.frame];
    const Vec3 p = data.oMi[fr.body].actPoint(fr.placement.p);
    const Mat3 Fx = skew(f.segment<3>(k));
    Mat6& W = data.oWc[fr.body];
    W.topRightCorner<3, 3>() -= Fx;
    W.bottomRightCorner<3, 3>() -= skew(p) * Fx;
    k += 3;
  }
}

void derivativesBackward(const Model& model, Data& data, bool with_point_forces) {
  data.dtau_dq.setZero();
  data.dtau_dv.setZero();
  data.M.setZero();
  for (int i = 1; i < model.nbodies; ++i) {
    data.Ycrb[i] = data.oY[i];
    const Motion& vi = data.ov[i];
    const Mat6 Y6 = data.oY[i].matrix();
    data.oBc[i].noalias() = forceCrossMatrix(vi) * Y6;
    data.oBc[i].noalias() -= Y6 * motionCrossMatrix(vi);
    data.oBc[i] += forceCrossOfMomentum(data.oh[i]);
  }
  for (int k = model.nbodies - 1; k > 0; --k) {
    const JointModel& jk = model.joints[k];
    const Inertia& Yc = data.Ycrb[k];
    const Mat6& Bc = data.oBc[k];
    const Mat6& Wc = data.oWc[k];
    // Columns of k, rows of the strict ancestors.
    for (int c = jk.idx_v; c < jk.idx_v + jk.nv; ++c) {
      const Motion S(data.J.col(c));
      Vec6 Phi = vec(Yc * Motion(data.dAdq.col(c))) + Bc * data.dVdq.col(c) +
                 vec(crossDual(S, data.oF[k]));
      if (with_point_forces) Phi.noalias() += Wc * data.J.col(c);
      const Vec6 Psi = vec(Yc * Motion(data.dAdv.col(c))) + Bc * data.J.col(c);
      const Vec6 Gam = vec(Yc * S);
      for (int j = model.parents[k]; j > 0; j = model.parents[j]) {
        const JointModel& jj = model.joints[j];
        for (int r = jj.idx_v; r < jj.idx_v + jj.nv; ++r) {
          const auto Sr = data.J.col(r);
          data.dtau_dq(r, c) = Sr.dot(Phi);
          data.dtau_dv(r, c) = Sr.dot(Psi);
          data.M(r, c) = Sr.dot(Gam);
        }
      }
    }
    // Rows of k, columns of k and of its ancestors.
    for (int r = jk.idx_v; r < jk.idx_v + jk.nv; ++r) {
      const Motion Sr(data.J.col(r));
      const Vec6 yr = vec(Yc * Sr);
      const Vec6 br = Bc.transpose() * data.J.col(r);
      Vec6 wr = Vec6::Zero();
      if (with_point_forces) wr.noalias() = Wc.transpose() * data.J.col(r);
      for (int j = k; j > 0; j = model.parents[j]) {
        const JointModel& jj = model.joints[j];
        for (int c = jj.idx_v; c < jj.idx_v + jj.nv; ++c) {
          double dq = yr.dot(data.dAdq.col(c)) + br.dot(data.dVdq.col(c));
          if (with_point_forces) dq += wr.dot(data.J.col(c));
          data.dtau_dq(r, c) = dq;
          data.dtau_dv(r, c) = yr.dot(data.dAdv.col(c)) + br.dot(data.J.col(c));
          data.M(r, c) = yr.dot(data.J.col(c));
        }
      }
    }
    const int p = model.parents[k];
    if (p > 0) {
      data.Ycrb[p] += data.Ycrb[k];
      data.oBc[p] += data.oBc[k];
      if (with_point_forces) data.oWc[p] += data.oWc[k];
    }
  }
}

// What the world pass leaves (Data::holds).
constexpr unsigned kWorldHolds =
    Data::kPlacements | Data::kJointJacobians | Data::kWorldMotions | Data::kWorldColumns;

}  // namespace

const VectorX& computeRneaWorld(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                                ConstVecRef a) {
  const detail::PassTag pass_tag(data, kWorldHolds, q);
  detail::checkState(__func__, model, q, v, a);
  worldPass<false>(model, data, q, v, a, nullptr, nullptr);
  return data.tau;
}

const VectorX& computeRneaWorld(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                                ConstVecRef a, const std::vector<FrameForce>& forces,
                                ConstVecRef f) {
  const detail::PassTag pass_tag(data, kWorldHolds, q);
  detail::checkState(__func__, model, q, v, a);
  detail::checkFrameForces(__func__, model, forces, f.size());
  worldPass<true>(model, data, q, v, a, &forces, f.data());
  return data.tau;
}

void computeRneaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                            ConstVecRef a) {
  const detail::PassTag pass_tag(data, kWorldHolds, q);
  detail::checkState(__func__, model, q, v, a);
  computeRneaWorld(model, data, q, v, a);
  derivativesBackward(model, data, false);
}

void computeRneaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                            ConstVecRef a, const std::vector<FrameForce>& forces, ConstVecRef f,
                            Eigen::Ref<MatrixX> dtau_df) {
  const detail::PassTag pass_tag(data, kWorldHolds, q);
  detail::checkState(__func__, model, q, v, a);
  detail::checkFrameForces(__func__, model, forces, f.size());
  detail::checkSize(__func__, "dtau_df rows", dtau_df.rows(), model.nv);
  detail::checkSize(__func__, "dtau_df cols", dtau_df.cols(), totalDim(forces));
  computeRneaWorld(model, data, q, v, a, forces, f);
  for (int i = 0; i < model.nbodies; ++i) data.oWc[i].setZero();
  pointForceCorrections(model, data, forces, f);
  derivativesBackward(model, data, true);
  // d tau / d f = -J^T: the point Jacobian (world-aligned) or the frame Jacobian (local).
  dtau_df.setZero();
  int k = 0;
  for (const FrameForce& c : forces) {
    const Frame& fr = model.frames[c.frame];
    const SE3 oMf = data.oMi[fr.body] * fr.placement;
    for (int b = fr.body; b > 0; b = model.parents[b]) {
      const JointModel& jb = model.joints[b];
      for (int col = jb.idx_v; col < jb.idx_v + jb.nv; ++col) {
        const Motion S(data.J.col(col));
        if (c.type == ContactType::Point) {
          dtau_df.row(col).segment<3>(k) = -(S.v + S.w.cross(oMf.p)).transpose();
        } else {
          const Motion Sf = oMf.actInv(S);
          dtau_df.row(col).segment<3>(k) = -Sf.v.transpose();
          dtau_df.row(col).segment<3>(k + 3) = -Sf.w.transpose();
        }
      }
    }
    k += contactDim(c.type);
  }
}

}  // namespace idmpc
