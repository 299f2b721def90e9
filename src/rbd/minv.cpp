#include "idmpc/rbd/minv.hpp"

#include <cassert>

#include <Eigen/Cholesky>

#include "joint_kernels.hpp"

namespace idmpc {

// M^-1 by the articulated-body recursions (Carpentier, 2018), in local body frames.
// Backward pass (leaves to root), for body i with dofs I and subtree columns T(i):
//   U_i = IA_i S_i,  D_i = S_i^T U_i,
//   Minv(I, I) = D_i^-1,   Minv(I, T(i) \ I) = -D_i^-1 S_i^T F_i(:, T(i) \ I),
//   F_parent(:, T(i)) += X_i^* (F_i(:, T(i)) + U_i Minv(I, T(i))),
//   IA_parent += X_i^* (IA_i - U_i D_i^-1 U_i^T) X_i.
// Forward pass (root to leaves), on the columns from I on, with P the accelerations:
//   Minv(I, :) -= D_i^-1 U_i^T X_i P_parent,   P_i = X_i P_parent + S_i Minv(I, :).
const MatrixX& computeMinverse(const Model& model, Data& data, ConstVecRef q) {
  assert(q.size() == model.nq);
  const int nv = model.nv;
  forwardKinematics(model, data, q);
  for (int i = 1; i < model.nbodies; ++i) {
    data.Yaba[i] = model.inertias[i].matrix();
    data.Fminv[i].setZero();
  }
  data.Minv.setZero();

  for (int i = model.nbodies - 1; i > 0; --i) {
    const JointModel& j = model.joints[i];
    const int iv = j.idx_v, n = j.nv;
    const int end = model.subtree_end_v[i];
    const auto S = model.motion_subspace.middleCols(iv, n);
    data.U.middleCols(iv, n).noalias() = data.Yaba[i] * S;
    if (n == 1) {
      data.Dinv(0, iv) = 1.0 / S.col(0).dot(data.U.col(iv));
    } else {
      const Mat6 D = data.U.middleCols<6>(iv);  // S = I for the 6-dof free-flyer
      data.Dinv.middleCols<6>(iv) = D.llt().solve(Mat6::Identity());
    }
    const auto Dinv = data.Dinv.block(0, iv, n, n);
    data.Minv.block(iv, iv, n, n) = Dinv;
    if (end > iv + n) {
      auto T = data.Ftmp.topLeftCorner(n, end - iv - n);
      T.noalias() = S.transpose() * data.Fminv[i].middleCols(iv + n, end - iv - n);
      auto row = data.Minv.block(iv, iv + n, n, end - iv - n);
      row.noalias() = Dinv * T;
      row = -row;
    }
    const int p = model.parents[i];
    if (p > 0) {
      const Mat6 A = kernels::actInvMatrix(data.liMi[i]);
      auto Fi = data.Fminv[i].middleCols(iv, end - iv);
      Fi.noalias() += data.U.middleCols(iv, n) * data.Minv.block(iv, iv, n, end - iv);
      data.Fminv[p].middleCols(iv, end - iv).noalias() += A.transpose() * Fi;
      Mat6 Ia = data.Yaba[i];
      if (n == 1) {
        Ia.noalias() -= (data.U.col(iv) * data.Dinv(0, iv)) * data.U.col(iv).transpose();
      } else {
        Ia.setZero();  // IA - IA IA^-1 IA
      }
      const Mat6 IaA = Ia * A;
      data.Yaba[p].noalias() += A.transpose() * IaA;
    }
  }

  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    const int iv = j.idx_v, n = j.nv;
    const int p = model.parents[i];
    auto Pi = data.Fminv[i].rightCols(nv - iv);
    if (p > 0) {
      const Mat6 A = kernels::actInvMatrix(data.liMi[i]);
      Pi.noalias() = A * data.Fminv[p].rightCols(nv - iv);
      auto T = data.Ftmp.topLeftCorner(n, nv - iv);
      T.noalias() = data.U.middleCols(iv, n).transpose() * Pi;
      data.Minv.block(iv, iv, n, nv - iv).noalias() -= data.Dinv.block(0, iv, n, n) * T;
    } else {
      Pi.setZero();
    }
    Pi.noalias() += model.motion_subspace.middleCols(iv, n) * data.Minv.block(iv, iv, n, nv - iv);
  }
  data.Minv.triangularView<Eigen::StrictlyLower>() = data.Minv.transpose();
  return data.Minv;
}

}  // namespace idmpc
