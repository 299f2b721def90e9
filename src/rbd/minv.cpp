#include "idmpc/rbd/minv.hpp"

#include <Eigen/Cholesky>

#include "checks.hpp"

namespace idmpc {

namespace {

// M^-1 by the articulated-body recursions (Carpentier, 2018), in world axes so that nothing
// is transformed between bodies, in computeMinverse's own workspace data.minv (aba's Yaba, U
// and Dinv are in body axes). With S_i the world motion subspace (data.J), IA_i the
// articulated inertia, I the dofs of body i and T(i) the columns of its subtree:
// Backward pass (leaves to root):
//   U_i = IA_i S_i,  D_i = S_i^T U_i,
//   Minv(I, I) = D_i^-1,   Minv(I, T(i) \ I) = -D_i^-1 S_i^T F_i(:, T(i) \ I),
//   F_parent(:, T(i)) += F_i(:, T(i)) + U_i Minv(I, T(i)),
//   IA_parent += IA_i - U_i D_i^-1 U_i^T.
// Forward pass (root to leaves), on the columns from I on, with P the accelerations:
//   Minv(I, :) -= D_i^-1 U_i^T P_parent,   P_i = P_parent + S_i Minv(I, :).
// The upper triangle is computed, then mirrored.

void minvBackwardPass(const Model& model, Data& data) {
  Data::MinvWorkspace& w = data.minv;
  for (int i = model.nbodies - 1; i > 0; --i) {
    const JointModel& j = model.joints[i];
    const int iv = j.idx_v;
    const int end = model.subtree_end_v[i];
    const int p = model.parents[i];
    Matrix6X& F = w.F[i];
    if (j.nv == 1) {
      const Vec6 S = data.J.col(iv);
      const Vec6 U = w.oYaba[i] * S;
      const double Dinv = 1.0 / S.dot(U);
      w.oU.col(iv) = U;
      w.oDinv(0, iv) = Dinv;
      data.Minv(iv, iv) = Dinv;
      for (int c = iv + 1; c < end; ++c) data.Minv(iv, c) = -Dinv * S.dot(F.col(c));
      if (p > 0) {
        Matrix6X& Fp = w.F[p];
        for (int c = iv; c < end; ++c) Fp.col(c) += F.col(c) + U * data.Minv(iv, c);
        w.oYaba[p] += w.oYaba[i];
        w.oYaba[p].noalias() -= (U * Dinv) * U.transpose();
      }
    } else {
      // Free-flyer (6 dofs; its S is invertible): generic blocks.
      const auto S = data.J.middleCols<6>(iv);
      const Mat6 U = w.oYaba[i] * S;
      const Mat6 D = S.transpose() * U;
      const Mat6 Dinv = D.llt().solve(Mat6::Identity());
      w.oU.middleCols<6>(iv) = U;
      w.oDinv.middleCols<6>(iv) = Dinv;
      data.Minv.block<6, 6>(iv, iv) = Dinv;
      const Mat6 DinvSt = Dinv * S.transpose();
      for (int c = iv + 6; c < end; ++c) data.Minv.block<6, 1>(iv, c) = -DinvSt * F.col(c);
      if (p > 0) {
        Matrix6X& Fp = w.F[p];
        for (int c = iv; c < end; ++c) {
          Fp.col(c) += F.col(c) + U * data.Minv.block<6, 1>(iv, c);
        }
        w.oYaba[p] += w.oYaba[i] - U * Dinv * U.transpose();
      }
    }
  }
}

void minvForwardPass(const Model& model, Data& data) {
  Data::MinvWorkspace& w = data.minv;
  const int nv = model.nv;
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    const int iv = j.idx_v;
    const int p = model.parents[i];
    Matrix6X& P = w.F[i];
    if (j.nv == 1) {
      const Vec6 S = data.J.col(iv);
      if (p > 0) {
        const Matrix6X& Pp = w.F[p];
        const Vec6 DU = w.oDinv(0, iv) * w.oU.col(iv);
        for (int c = iv; c < nv; ++c) {
          data.Minv(iv, c) -= DU.dot(Pp.col(c));
          P.col(c) = Pp.col(c) + S * data.Minv(iv, c);
        }
      } else {
        for (int c = iv; c < nv; ++c) P.col(c) = S * data.Minv(iv, c);
      }
    } else {
      const auto S = data.J.middleCols<6>(iv);
      if (p > 0) {
        const Matrix6X& Pp = w.F[p];
        const Mat6 DUt = w.oDinv.middleCols<6>(iv) * w.oU.middleCols<6>(iv).transpose();
        for (int c = iv; c < nv; ++c) {
          data.Minv.block<6, 1>(iv, c) -= DUt * Pp.col(c);
          P.col(c) = Pp.col(c) + S * data.Minv.block<6, 1>(iv, c);
        }
      } else {
        for (int c = iv; c < nv; ++c) P.col(c) = S * data.Minv.block<6, 1>(iv, c);
      }
    }
  }
}

}  // namespace

const MatrixX& computeMinverse(const Model& model, Data& data, ConstVecRef q) {
  const detail::PassTag pass_tag(data, Data::kPlacements | Data::kJointJacobians, q, true);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkRootQuaternion(__func__, model, q);
  computeJointJacobians(model, data, q);
  data.Minv.setZero();  // entries outside a body's subtree start at zero in the forward pass
  for (int i = 1; i < model.nbodies; ++i) {
    data.minv.oYaba[i] = model.inertias[i].transformedBy(data.oMi[i]).matrix();
    const JointModel& j = model.joints[i];
    data.minv.F[i].middleCols(j.idx_v, model.subtree_end_v[i] - j.idx_v).setZero();
  }
  minvBackwardPass(model, data);
  minvForwardPass(model, data);
  for (int c = 0; c < model.nv; ++c) {
    for (int r = c + 1; r < model.nv; ++r) data.Minv(r, c) = data.Minv(c, r);
  }
  return data.Minv;
}

}  // namespace idmpc
