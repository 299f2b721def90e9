#include "idmpc/rbd/frame_derivatives.hpp"

#include "checks.hpp"
#include "forward_pass.hpp"

namespace idmpc {

// With V = (nu, w) and A = (alpha, dw) the body's world velocity and acceleration (spatial,
// at the world origin), a point p of the body has pdot = nu + w x p and
// pddot = alpha + dw x p + w x pdot. For a column c that moves the body, with S_c its world
// motion, dV/dq_c = S_c x V + D_c and dA/dq_c = S_c x A + D_c x V + A_c (see
// rnea_derivatives.cpp), dV/dv_c = S_c, dA/dv_c = E_c - V x S_c, dA/da_c = S_c, and
// dp/dq_c = nu_c + w_c x p.

void computeKinematicsWorld(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                            ConstVecRef a) {
  const detail::PassTag pass_tag(data, Data::kPlacements | Data::kJointJacobians |
                                           Data::kWorldMotions | Data::kWorldColumns, q);
  detail::checkState(__func__, model, q, v, a);
  kernels::worldForwardPass<kernels::Order::Acceleration>(model, data, q.data(), v.data(),
                                                          a.data(), [](int) {});
}

namespace {

// What the frame values read (oMi, ov, oa), and what the derivatives read besides (J and the
// per-dof columns of the world pass).
constexpr unsigned kFrameValues = Data::kPlacements | Data::kWorldMotions;
constexpr unsigned kFrameDerivatives = kFrameValues | Data::kJointJacobians | Data::kWorldColumns;

struct PointState {
  Vec3 p, pdot;
  Motion V, A;
};

PointState pointState(const Model& model, const Data& data, int frame) {
  const Frame& fr = model.frames[frame];
  PointState s;
  if (fr.body == 0) {
    s.p = fr.placement.p;
    s.pdot.setZero();
    return s;
  }
  s.p = data.oMi[fr.body].actPoint(fr.placement.p);
  s.V = data.ov[fr.body];
  s.A = data.oa[fr.body];
  s.pdot = s.V.v + s.V.w.cross(s.p);
  return s;
}

// The derivative columns of one dof c for a point.
struct PointColumn {
  Vec3 jp, dpdot_dq, dpddot_dq, dpddot_dv;
};

PointColumn pointColumn(const Data& data, const PointState& s, int c) {
  PointColumn col;
  const Motion S(data.J.col(c));
  const Motion D(data.dVdq.col(c));
  const Motion Aq(data.dAdq_nog.col(c));
  const Motion E(data.dAdv.col(c));
  col.jp = S.v + S.w.cross(s.p);
  const Motion dV = S.cross(s.V) + D;
  col.dpdot_dq = dV.v + dV.w.cross(s.p) + s.V.w.cross(col.jp);
  const Motion dA = S.cross(s.A) + D.cross(s.V) + Aq;
  col.dpddot_dq = dA.v + dA.w.cross(s.p) + s.A.w.cross(col.jp) + dV.w.cross(s.pdot) +
                  s.V.w.cross(col.dpdot_dq);
  const Motion dAv = E - s.V.cross(S);
  col.dpddot_dv = dAv.v + dAv.w.cross(s.p) + S.w.cross(s.pdot) + s.V.w.cross(col.jp);
  return col;
}

}  // namespace

Vec3 framePointPosition(const Model& model, const Data& data, int frame) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, Data::kPlacements);
  return pointState(model, data, frame).p;
}

Vec3 framePointVelocity(const Model& model, const Data& data, int frame) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, kFrameValues);
  return pointState(model, data, frame).pdot;
}

Vec3 framePointAcceleration(const Model& model, const Data& data, int frame) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, kFrameValues);
  const PointState s = pointState(model, data, frame);
  return s.A.v + s.A.w.cross(s.p) + s.V.w.cross(s.pdot);
}

void framePointDerivatives(const Model& model, const Data& data, int frame,
                           Eigen::Ref<Matrix3X> dp_dq, Eigen::Ref<Matrix3X> dpdot_dq,
                           Eigen::Ref<Matrix3X> dpddot_dq, Eigen::Ref<Matrix3X> dpddot_dv) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, kFrameDerivatives);
  dp_dq.setZero();
  dpdot_dq.setZero();
  dpddot_dq.setZero();
  dpddot_dv.setZero();
  const PointState s = pointState(model, data, frame);
  kernels::forEachDofToRoot(model, model.frames[frame].body, [&](int c) {
    const PointColumn col = pointColumn(data, s, c);
    dp_dq.col(c) = col.jp;
    dpdot_dq.col(c) = col.dpdot_dq;
    dpddot_dq.col(c) = col.dpddot_dq;
    dpddot_dv.col(c) = col.dpddot_dv;
  });
}

void framePointVjp(const Model& model, const Data& data, int frame, const Vec3& w, double cp,
                   double cv, double ca, Eigen::Ref<VectorX> out_dq, Eigen::Ref<VectorX> out_dv,
                   Eigen::Ref<VectorX> out_da) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, kFrameValues | Data::kJointJacobians);
  // The rows of framePointDerivatives, paired with w, written as S_c . G + D_c . G1 +
  // Aq_c . G2 (+ E_c . G2 for the velocity rows), with the columns of pointColumn: D_c =
  // v_lambda x S_c, Aq_c = a_lambda x S_c + v_lambda x D_c, E_c = (v_k + v_lambda) x S_c. For
  // a 3-vector u let P(u) = (u, p x u), so that u . (S.v + S.w x p) = S . P(u); with
  // P = P(w), w1 = w x V.w and Fn = (0, pdot x w):
  //   w . jp = S . P
  //   w . dpdot/dq = S . (V x* P + P(w1)) + D . P
  //   w . dpddot/dq = S . Q + D . K + Aq . P,   w . dpddot/dv = S . K + E . P
  //   K = V x* P + Fn + P(w1),
  //   Q = A x* P + P(w x A.w) + V x* (Fn + P(w1)) + P(w1 x V.w).
  // Then y . (x cross S) = -(x x* y) . S turns each column into S_c paired with a force of
  // the body, so the products cost a few cross products per body on the path.
  const PointState s = pointState(model, data, frame);
  auto atPoint = [&s](const Vec3& u) { return Force(u, s.p.cross(u)); };
  const Force P = atPoint(w);
  const Vec3 w1 = w.cross(s.V.w);
  const Force Pw1 = atPoint(w1);
  const Force Fn(Vec3::Zero(), s.pdot.cross(w));
  const Force K = crossDual(s.V, P) + Fn + Pw1;
  const Force Q = crossDual(s.A, P) + atPoint(w.cross(s.A.w)) + crossDual(s.V, Fn + Pw1) +
                  atPoint(w1.cross(s.V.w));
  const Force g0 = P * cp + (K - Fn) * cv + Q * ca;  // pairs with S
  const Force g1 = P * cv + K * ca;                  // pairs with D (and S in the v rows)
  const Force g2 = P * ca;                           // pairs with Aq, E (and S in the a rows)
  const Motion zero;
  for (int b = model.frames[frame].body; b > 0; b = model.parents[b]) {
    const int p = model.parents[b];
    const Motion& vp = p > 0 ? data.ov[p] : zero;
    const Motion& ap = p > 0 ? data.oa[p] : zero;
    const Force vp_g2 = crossDual(vp, g2);
    const Force gq = g0 - crossDual(vp, g1) - crossDual(ap, g2) + crossDual(vp, vp_g2);
    const Force gv = g1 - crossDual(data.ov[b], g2) - vp_g2;
    const JointModel& j = model.joints[b];
    for (int c = j.idx_v; c < j.idx_v + j.nv; ++c) {
      const Motion S(data.J.col(c));
      out_dq[c] += gq.dot(S);
      out_dv[c] += gv.dot(S);
      out_da[c] += g2.dot(S);
    }
  }
}

Motion frameSurfaceVelocity(const Model& model, const Data& data, int frame) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, kFrameValues);
  const Frame& fr = model.frames[frame];
  if (fr.body == 0) return Motion();
  return (data.oMi[fr.body] * fr.placement).actInv(data.ov[fr.body]);
}

Motion frameSurfaceAcceleration(const Model& model, const Data& data, int frame) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, kFrameValues);
  const Frame& fr = model.frames[frame];
  if (fr.body == 0) return Motion();
  return (data.oMi[fr.body] * fr.placement).actInv(data.oa[fr.body]);
}

namespace {
struct SurfaceColumn {
  Motion J, dV_dq, dA_dq, dA_dv;
};
SurfaceColumn surfaceColumn(const Data& data, const SE3& oMf, const Motion& V, int c) {
  const Motion S(data.J.col(c));
  const Motion D(data.dVdq.col(c));
  SurfaceColumn col;
  col.J = oMf.actInv(S);
  col.dV_dq = oMf.actInv(D);
  col.dA_dq = oMf.actInv(D.cross(V) + Motion(data.dAdq_nog.col(c)));
  col.dA_dv = oMf.actInv(Motion(data.dAdv.col(c)) - V.cross(S));
  return col;
}
}  // namespace

void frameSurfaceDerivatives(const Model& model, const Data& data, int frame,
                             Eigen::Ref<Matrix6X> dV_dq, Eigen::Ref<Matrix6X> dV_dv,
                             Eigen::Ref<Matrix6X> dA_dq, Eigen::Ref<Matrix6X> dA_dv) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, kFrameDerivatives);
  dV_dq.setZero();
  dV_dv.setZero();
  dA_dq.setZero();
  dA_dv.setZero();
  const Frame& fr = model.frames[frame];
  if (fr.body == 0) return;
  const SE3 oMf = data.oMi[fr.body] * fr.placement;
  const Motion& V = data.ov[fr.body];
  kernels::forEachDofToRoot(model, fr.body, [&](int c) {
    const SurfaceColumn col = surfaceColumn(data, oMf, V, c);
    dV_dq.col(c) = col.dV_dq.toVector();
    dV_dv.col(c) = col.J.toVector();
    dA_dq.col(c) = col.dA_dq.toVector();
    dA_dv.col(c) = col.dA_dv.toVector();
  });
}

void frameSurfaceVjp(const Model& model, const Data& data, int frame, const Vec6& w, double cp,
                     double cv, double ca, Eigen::Ref<VectorX> out_dq, Eigen::Ref<VectorX> out_dv,
                     Eigen::Ref<VectorX> out_da) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, kFrameDerivatives);
  const Frame& fr = model.frames[frame];
  if (fr.body == 0) return;
  const SE3 oMf = data.oMi[fr.body] * fr.placement;
  const Motion& V = data.ov[fr.body];
  kernels::forEachDofToRoot(model, fr.body, [&](int c) {
    const SurfaceColumn col = surfaceColumn(data, oMf, V, c);
    const double wj = w.dot(col.J.toVector());
    out_dq[c] += cp * wj + cv * w.dot(col.dV_dq.toVector()) + ca * w.dot(col.dA_dq.toVector());
    out_dv[c] += cv * wj + ca * w.dot(col.dA_dv.toVector());
    out_da[c] += ca * wj;
  });
}

}  // namespace idmpc
