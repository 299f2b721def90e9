#include "idmpc/rbd/crba.hpp"

#include <cassert>

#include "joint_kernels.hpp"

namespace idmpc {

// Composite rigid-body algorithm in world axes: with oS the world-frame motion subspaces
// (data.J) and oYcrb_i the composite inertia of subtree(i) in world axes, for every body i
//   F_i = oYcrb_i oS_i,   M(i, subtree(i)) = oS_i^T [F_k]_{k in subtree(i)}.
// Composite inertias add without transforms because they all live in the world frame.
const MatrixX& crba(const Model& model, Data& data, ConstVecRef q) {
  assert(q.size() == model.nq);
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
    const int end = model.subtree_end_v[i];
    data.M.block(j.idx_v, j.idx_v, j.nv, end - j.idx_v).noalias() =
        data.J.middleCols(j.idx_v, j.nv).transpose() * data.Fcrb.middleCols(j.idx_v, end - j.idx_v);
    const int p = model.parents[i];
    if (p > 0) data.Ycrb[p] += Y;
  }
  data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose();
  return data.M;
}

}  // namespace idmpc
