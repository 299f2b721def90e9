#include "idmpc/rbd/crba.hpp"

#include "checks.hpp"

namespace idmpc {

// Composite rigid-body algorithm in world axes: with oS the world-frame motion subspaces
// (data.J) and oYcrb_i the composite inertia of subtree(i) in world axes, for every body i
//   F_i = oYcrb_i oS_i,   M(i, subtree(i)) = oS_i^T [F_k]_{k in subtree(i)}.
// Composite inertias add without transforms because they all live in the world frame.
const MatrixX& crba(const Model& model, Data& data, ConstVecRef q) {
  const detail::PassTag pass_tag(data, Data::kPlacements | Data::kJointJacobians, q, true);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkRootQuaternion(__func__, model, q);
  computeJointJacobians(model, data, q);
  for (int i = 1; i < model.nbodies; ++i) {
    data.Ycrb[i] = model.inertias[i].transformedBy(data.oMi[i]);
  }
  data.M.setZero();
  for (int i = model.nbodies - 1; i > 0; --i) {
    const JointModel& j = model.joints[i];
    const Inertia& Y = data.Ycrb[i];
    for (int k = 0; k < j.nv; ++k) {
      const Force F = Y * Motion(data.J.col(j.idx_v + k));
      data.Fcrb.col(j.idx_v + k) << F.f, F.n;
    }
    // M(I, T(i)) by 6-vector dot products (fixed size: no dynamic-product dispatch per body).
    const int end = model.subtree_end_v[i];
    for (int r = j.idx_v; r < j.idx_v + j.nv; ++r) {
      const Vec6 s = data.J.col(r);
      for (int c = r; c < end; ++c) data.M(c, r) = data.M(r, c) = s.dot(data.Fcrb.col(c));
    }
    const int p = model.parents[i];
    if (p > 0) data.Ycrb[p] += Y;
  }
  return data.M;
}

}  // namespace idmpc
