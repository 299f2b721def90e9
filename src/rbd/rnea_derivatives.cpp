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

// B_i in blocks (linear first), for Y_i = (m, c, I) (mass, first moment m com, rotational
// inertia at the origin), v_i = (v, w) and its momentum h_i = Y_i v_i = (h_f, h_n), h_f =
// m v + w x c. With [a]x [b]x - [b]x [a]x = [a x b]x and [a]x [b]x = b a^T - (a.b) E:
//   B_i = [[0, -2 [h_f]x], [0, Bww]],
//   Bww = 2 (v.c) E - v c^T - c v^T + P + P^T - [h_n]x,   P = [w]x I   (I symmetric),
// so B_i D depends on the angular part of D alone. The left three columns are zero; the right
// ones are written element by element (the 6x6 form v x* Y - Y v x + [. x* h] takes two 6x6
// matrix products, and 3x3 blocks built from skew matrices went through the stack with
// store-forwarding stalls).
IDMPC_ALWAYS_INLINE void bodyVelocityOperator(const Inertia& Y, const Motion& vi, const Force& h,
                                              Mat6& B) {
  B.leftCols<3>().setZero();
  const Vec3& hf = h.f;
  B(0, 3) = 0.0;
  B(1, 3) = -2.0 * hf.z();
  B(2, 3) = 2.0 * hf.y();
  B(0, 4) = 2.0 * hf.z();
  B(1, 4) = 0.0;
  B(2, 4) = -2.0 * hf.x();
  B(0, 5) = -2.0 * hf.y();
  B(1, 5) = 2.0 * hf.x();
  B(2, 5) = 0.0;
  const Vec3& w = vi.w;
  const Vec3& v = vi.v;
  const Vec3& c = Y.h;
  const Mat3& I = Y.I;
  // P = [w]x I, P(r, j) = (w x I_j)_r.
  double P[3][3];
  for (int j = 0; j < 3; ++j) {
    P[0][j] = w.y() * I(2, j) - w.z() * I(1, j);
    P[1][j] = w.z() * I(0, j) - w.x() * I(2, j);
    P[2][j] = w.x() * I(1, j) - w.y() * I(0, j);
  }
  const double vc2 = 2.0 * v.dot(c);
  const Vec3& hn = h.n;
  // nx = -[h_n]x.
  const double nx[3][3] = {
      {0.0, hn.z(), -hn.y()}, {-hn.z(), 0.0, hn.x()}, {hn.y(), -hn.x(), 0.0}};
  for (int j = 0; j < 3; ++j) {
    for (int r = 0; r < 3; ++r) {
      B(3 + r, 3 + j) =
          P[r][j] + P[j][r] - v[r] * c[j] - c[r] * v[j] + nx[r][j] + (r == j ? vc2 : 0.0);
    }
  }
}

// The world forward pass (forward_pass.hpp) with the body inertias, momenta and forces. (Its
// own function, without the external forces: GCC clones a function that is always called
// with the same constant arguments, and the clone does not keep IDMPC_FLATTEN.)
IDMPC_FLATTEN void worldForward(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                                ConstVecRef a) {
  kernels::worldForwardPass<kernels::Order::Acceleration>(
      model, data, q.data(), v.data(), a.data(), [&](int i) {
        const Inertia Y = model.inertias[i].transformedBy(data.oMi[i]);
        const Motion& vi = data.ov[i];
        const Force h = Y * vi;
        data.oY[i] = Y;
        data.oh[i] = h;
        data.oF[i] = Y * data.oa_gf[i] + crossDual(vi, h);
      });
}

// The external forces (world), subtracted from the body forces of their bodies.
void worldExternalForces(const Model& model, Data& data, const std::vector<FrameForce>& forces,
                         const double* f) {
  for (int i = 0; i < model.nbodies; ++i) data.ofext[i].setZero();
  int k = 0;
  for (const FrameForce& c : forces) {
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

// The backward pass: the subtree forces and the torques tau_c = S_c^T F_i, a dot product per
// dof half by half (a product with a dynamic middleCols block costs more than the arithmetic at
// one or six columns, and F_i as a 6-vector would be read as packets just after its halves
// were stored).
void worldBackward(const Model& model, Data& data) {
  for (int i = model.nbodies - 1; i > 0; --i) {
    const JointModel& j = model.joints[i];
    const Force& Fi = data.oF[i];
    for (int c = j.idx_v; c < j.idx_v + j.nv; ++c) {
      data.tau[c] = Fi.f.dot(data.J.col(c).head<3>()) + Fi.n.dot(data.J.col(c).tail<3>());
    }
    const int p = model.parents[i];
    if (p > 0) data.oF[p] += data.oF[i];
  }
}

// The whole world RNEA pass, with the external forces when given.
void worldPass(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef a,
               const std::vector<FrameForce>* forces, const double* f) {
  worldForward(model, data, q, v, a);
  if (forces) worldExternalForces(model, data, *forces, f);
  worldBackward(model, data);
}

// The point-force corrections W_e (see above), added to oWc of each contact's body. W_e, too,
// has zero left columns.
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

// The subtree operators Bc and Wc have zero left columns (above): their products read the
// right three columns, on the angular part of the motion (D_c.w, S_c.w), and their transposed
// products give a pure moment. Those columns of body k's Bc and Wc as 3x3 blocks, the rows of
// the force (Bf, Wf) and of the moment (Bn, Wn).
struct SubtreeBlocks {
  const Mat6& Bc;
  const Mat6& Wc;
  auto Bf() const { return Bc.topRightCorner<3, 3>(); }
  auto Bn() const { return Bc.bottomRightCorner<3, 3>(); }
  auto Wf() const { return Wc.topRightCorner<3, 3>(); }
  auto Wn() const { return Wc.bottomRightCorner<3, 3>(); }
};

// Row r of joint k, in the columns of k and of its ancestors: yr = Ycrb_k S_r, and Bc^T S_r
// (Wc^T S_r) a pure moment br (wr).
IDMPC_ALWAYS_INLINE void jointRow(const Model& model, Data& data, int k, int r, const Force& yr,
                                  const SubtreeBlocks& O, bool with_point_forces) {
  const auto Srv = data.J.col(r).head<3>();
  const auto Srw = data.J.col(r).tail<3>();
  Vec3 br = O.Bf().transpose() * Srv;
  br.noalias() += O.Bn().transpose() * Srw;
  Vec3 wr = Vec3::Zero();
  if (with_point_forces) {
    wr.noalias() = O.Wf().transpose() * Srv;
    wr.noalias() += O.Wn().transpose() * Srw;
  }
  for (int j = k; j > 0; j = model.parents[j]) {
    const JointModel& jj = model.joints[j];
    for (int c = jj.idx_v; c < jj.idx_v + jj.nv; ++c) {
      const auto Sv = data.J.col(c).head<3>();
      const auto Sw = data.J.col(c).tail<3>();
      double dq = yr.f.dot(data.dAdq.col(c).head<3>()) + yr.n.dot(data.dAdq.col(c).tail<3>()) +
                  br.dot(data.dVdq.col(c).tail<3>());
      if (with_point_forces) dq += wr.dot(Sw);
      data.dtau_dq(r, c) = dq;
      data.dtau_dv(r, c) =
          yr.f.dot(data.dAdv.col(c).head<3>()) + yr.n.dot(data.dAdv.col(c).tail<3>()) + br.dot(Sw);
      if (j == k) data.M(r, c) = yr.f.dot(Sv) + yr.n.dot(Sw);
    }
  }
}

// The backward pass of the derivatives: dtau/dq, dtau/dv and M, body k from the leaves up, with
// the sums Ycrb, Bc (and Wc) over its subtree. The sums stay forces (linear and angular halves)
// and the dots are taken half by half: 6-vectors assembled from two halves and then read as
// packets stall on store forwarding. (The rows of k are a function of their own; the columns of
// k stay here: in a function of their own, GCC fuses their products into FMAs differently and
// the results change in the last bit.)
IDMPC_FLATTEN void derivativesBackward(const Model& model, Data& data, bool with_point_forces) {
  data.dtau_dq.setZero();
  data.dtau_dv.setZero();
  data.M.setZero();
  for (int i = 1; i < model.nbodies; ++i) {
    data.Ycrb[i] = data.oY[i];
    bodyVelocityOperator(data.oY[i], data.ov[i], data.oh[i], data.oBc[i]);
  }
  for (int k = model.nbodies - 1; k > 0; --k) {
    const JointModel& jk = model.joints[k];
    const Inertia& Yc = data.Ycrb[k];
    const SubtreeBlocks O{data.oBc[k], data.oWc[k]};
    // Columns of k, rows of the strict ancestors. M is symmetric: M(c, r) = M(r, c) there.
    Force gam[6];  // Ycrb_k S_c per column of k (a joint has at most 6)
    for (int c = jk.idx_v; c < jk.idx_v + jk.nv; ++c) {
      const Motion S(data.J.col(c));
      const Vec3 Dw = data.dVdq.col(c).tail<3>();
      Force Phi = Yc * Motion(data.dAdq.col(c)) + crossDual(S, data.oF[k]);
      Phi.f.noalias() += O.Bf() * Dw;
      Phi.n.noalias() += O.Bn() * Dw;
      if (with_point_forces) {
        Phi.f.noalias() += O.Wf() * S.w;
        Phi.n.noalias() += O.Wn() * S.w;
      }
      Force Psi = Yc * Motion(data.dAdv.col(c));
      Psi.f.noalias() += O.Bf() * S.w;
      Psi.n.noalias() += O.Bn() * S.w;
      const Force& Gam = gam[c - jk.idx_v] = Yc * S;
      for (int j = model.parents[k]; j > 0; j = model.parents[j]) {
        const JointModel& jj = model.joints[j];
        for (int r = jj.idx_v; r < jj.idx_v + jj.nv; ++r) {
          const auto Sv = data.J.col(r).head<3>();
          const auto Sw = data.J.col(r).tail<3>();
          data.dtau_dq(r, c) = Phi.f.dot(Sv) + Phi.n.dot(Sw);
          data.dtau_dv(r, c) = Psi.f.dot(Sv) + Psi.n.dot(Sw);
          data.M(c, r) = data.M(r, c) = Gam.f.dot(Sv) + Gam.n.dot(Sw);
        }
      }
    }
    for (int r = jk.idx_v; r < jk.idx_v + jk.nv; ++r) {
      jointRow(model, data, k, r, gam[r - jk.idx_v], O, with_point_forces);
    }
    const int p = model.parents[k];
    if (p > 0) {
      data.Ycrb[p] += data.Ycrb[k];
      data.oBc[p].rightCols<3>() += data.oBc[k].rightCols<3>();
      if (with_point_forces) data.oWc[p].rightCols<3>() += data.oWc[k].rightCols<3>();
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
  worldPass(model, data, q, v, a, nullptr, nullptr);
  return data.tau;
}

const VectorX& computeRneaWorld(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                                ConstVecRef a, const std::vector<FrameForce>& forces,
                                ConstVecRef f) {
  const detail::PassTag pass_tag(data, kWorldHolds, q);
  detail::checkState(__func__, model, q, v, a);
  detail::checkFrameForces(__func__, model, forces, f.size());
  worldPass(model, data, q, v, a, &forces, f.data());
  return data.tau;
}

void computeRneaDerivatives(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                            ConstVecRef a) {
  const detail::PassTag pass_tag(data, kWorldHolds, q);
  detail::checkState(__func__, model, q, v, a);
  worldPass(model, data, q, v, a, nullptr, nullptr);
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
  worldPass(model, data, q, v, a, &forces, f.data());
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
