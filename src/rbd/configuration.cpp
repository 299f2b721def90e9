#include "idmpc/rbd/configuration.hpp"

#include "checks.hpp"

#include <cmath>

#include "idmpc/error.hpp"
#include "idmpc/spatial/lie.hpp"

namespace idmpc {

void checkVector(ConstVecRef x, Eigen::Index size, const char* what) {
  if (x.size() != size) fail(what, ": expected size ", size, ", got ", x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    if (!std::isfinite(x[k])) fail(what, ": entry ", k, " is not finite (", x[k], ")");
  }
}

void integrate(const Model& model, ConstVecRef q, ConstVecRef v, Eigen::Ref<VectorX> out) {
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "out", out.size(), model.nq);
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    if (j.kind != JointKind::FreeFlyer) {
      out[j.idx_q] = q[j.idx_q] + v[j.idx_v];
      continue;
    }
    const Eigen::Map<const Quat> quat(q.data() + j.idx_q + 3);
    const SE3 M0(quat.normalized().toRotationMatrix(), q.segment<3>(j.idx_q));
    const SE3 M1 = M0 * exp6(Motion(v.segment<3>(j.idx_v), v.segment<3>(j.idx_v + 3)));
    Quat q1(M1.R);
    // Keep the quaternion in the hemisphere of the input, so that small steps stay small.
    if (q1.coeffs().dot(quat.coeffs()) < 0.0) q1.coeffs() *= -1.0;
    out.segment<3>(j.idx_q) = M1.p;
    out.segment<4>(j.idx_q + 3) = q1.normalized().coeffs();
  }
}

VectorX integrate(const Model& model, ConstVecRef q, ConstVecRef v) {
  VectorX out(model.nq);
  integrate(model, q, v, out);
  return out;
}

void difference(const Model& model, ConstVecRef q0, ConstVecRef q1, Eigen::Ref<VectorX> out) {
  detail::checkSize(__func__, "q0", q0.size(), model.nq);
  detail::checkSize(__func__, "q1", q1.size(), model.nq);
  detail::checkSize(__func__, "out", out.size(), model.nv);
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    if (j.kind != JointKind::FreeFlyer) {
      out[j.idx_v] = q1[j.idx_q] - q0[j.idx_q];
      continue;
    }
    const Eigen::Map<const Quat> a(q0.data() + j.idx_q + 3);
    const Eigen::Map<const Quat> b(q1.data() + j.idx_q + 3);
    const SE3 M0(a.normalized().toRotationMatrix(), q0.segment<3>(j.idx_q));
    const SE3 M1(b.normalized().toRotationMatrix(), q1.segment<3>(j.idx_q));
    const Motion nu = log6(M0.actInv(M1));
    out.segment<3>(j.idx_v) = nu.v;
    out.segment<3>(j.idx_v + 3) = nu.w;
  }
}

VectorX difference(const Model& model, ConstVecRef q0, ConstVecRef q1) {
  VectorX out(model.nv);
  difference(model, q0, q1, out);
  return out;
}

void coordinateGradientToTangent(const Model& model, ConstVecRef q, ConstVecRef g,
                                 Eigen::Ref<VectorX> out) {
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "g", g.size(), model.nq);
  detail::checkSize(__func__, "out", out.size(), model.nv);
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    if (j.kind != JointKind::FreeFlyer) {
      out[j.idx_v] = g[j.idx_q];
      continue;
    }
    const Eigen::Map<const Quat> quat(q.data() + j.idx_q + 3);
    const Mat3 R = quat.normalized().toRotationMatrix();
    out.segment<3>(j.idx_v) = R.transpose() * g.segment<3>(j.idx_q);
    // d(q (x) (d/2, 0))/dd: vector part 1/2 (w E + [xyz]x), scalar part -1/2 xyz^T.
    const Vec3 xyz = quat.vec();
    const Vec3 gv = g.segment<3>(j.idx_q + 3);
    const double gw = g[j.idx_q + 6];
    out.segment<3>(j.idx_v + 3) =
        0.5 * (quat.w() * gv + skew(xyz).transpose() * gv - gw * xyz);
  }
}

VectorX neutralConfiguration(const Model& model) {
  VectorX q = VectorX::Zero(model.nq);
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    if (j.kind == JointKind::FreeFlyer) q[j.idx_q + 6] = 1.0;
  }
  return q;
}

VectorX randomConfiguration(const Model& model, std::mt19937& rng) {
  VectorX q = neutralConfiguration(model);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    if (j.kind == JointKind::FreeFlyer) {
      for (int k = 0; k < 3; ++k) q[j.idx_q + k] = unit(rng);
      Vec4 quat(normal(rng), normal(rng), normal(rng), normal(rng));
      q.segment<4>(j.idx_q + 3) = quat.normalized();
      continue;
    }
    const double bound = j.kind == JointKind::Revolute ? M_PI : 1.0;
    const double lo = std::max(model.lower_position_limit[j.idx_q], -bound);
    const double hi = std::min(model.upper_position_limit[j.idx_q], bound);
    q[j.idx_q] = lo + 0.5 * (unit(rng) + 1.0) * (hi - lo);
  }
  return q;
}

void normalizeConfiguration(const Model& model, Eigen::Ref<VectorX> q) {
  detail::checkSize(__func__, "q", q.size(), model.nq);
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    if (j.kind != JointKind::FreeFlyer) continue;
    const double n = q.segment<4>(j.idx_q + 3).norm();
    // A zero quaternion has no direction to normalise to (Eigen would leave it zero).
    if (!(n > 1e-12) || !std::isfinite(n)) {
      fail("normalizeConfiguration: joint '", model.joint_names[i], "' has the quaternion (",
           q.segment<4>(j.idx_q + 3).transpose(), "), which is zero or not finite");
    }
    q.segment<4>(j.idx_q + 3) /= n;
  }
}

}  // namespace idmpc

namespace idmpc {
namespace {

SE3 freeFlyerPlacement(ConstVecRef q, int idx_q) {
  const Eigen::Map<const Quat> quat(q.data() + idx_q + 3);
  return SE3(quat.normalized().toRotationMatrix(), q.segment<3>(idx_q));
}

// nu = log6(M0^-1 M1) of a free-flyer.
Motion freeFlyerDifference(ConstVecRef q0, ConstVecRef q1, int idx_q) {
  return log6(freeFlyerPlacement(q0, idx_q).actInv(freeFlyerPlacement(q1, idx_q)));
}

// Writes the per-joint blocks of a block-diagonal Jacobian: `scalar` on 1-dof joints and
// block(j) (6x6) on free-flyers.
template <typename Block>
void blockDiagonal(const Model& model, double scalar, Eigen::Ref<MatrixX> J, Block&& block) {
  detail::checkSize(__func__, "J rows", J.rows(), model.nv);
  detail::checkSize(__func__, "J cols", J.cols(), model.nv);
  J.setZero();
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    if (j.kind == JointKind::FreeFlyer) {
      J.block<6, 6>(j.idx_v, j.idx_v) = block(j);
    } else {
      J(j.idx_v, j.idx_v) = scalar;
    }
  }
}

}  // namespace

void dIntegrateDq(const Model& model, ConstVecRef, ConstVecRef v, Eigen::Ref<MatrixX> J) {
  detail::checkSize(__func__, "v", v.size(), model.nv);
  blockDiagonal(model, 1.0, J, [&](const JointModel& j) {
    return exp6(-v.segment<6>(j.idx_v)).toActionMatrix();
  });
}

void dIntegrateDv(const Model& model, ConstVecRef, ConstVecRef v, Eigen::Ref<MatrixX> J) {
  detail::checkSize(__func__, "v", v.size(), model.nv);
  blockDiagonal(model, 1.0, J, [&](const JointModel& j) {
    return Jexp6(Vec6(v.segment<6>(j.idx_v)));
  });
}

void dDifferenceDq0(const Model& model, ConstVecRef q0, ConstVecRef q1, Eigen::Ref<MatrixX> J) {
  detail::checkSize(__func__, "q0", q0.size(), model.nq);
  detail::checkSize(__func__, "q1", q1.size(), model.nq);
  blockDiagonal(model, -1.0, J, [&](const JointModel& j) {
    return Mat6(-Jlog6(-freeFlyerDifference(q0, q1, j.idx_q)));
  });
}

void dDifferenceDq1(const Model& model, ConstVecRef q0, ConstVecRef q1, Eigen::Ref<MatrixX> J) {
  detail::checkSize(__func__, "q0", q0.size(), model.nq);
  detail::checkSize(__func__, "q1", q1.size(), model.nq);
  blockDiagonal(model, 1.0, J, [&](const JointModel& j) {
    return Jlog6(freeFlyerDifference(q0, q1, j.idx_q));
  });
}

namespace {

// out = B x for a block-diagonal B: `scalar` on 1-dof joints and block(k, j) (6x6) on the k-th
// free-flyer j. out may alias x.
template <typename Block>
void applyBlockDiagonal(const Model& model, double scalar, ConstVecRef x, Eigen::Ref<VectorX> out,
                        Block&& block) {
  detail::checkSize(__func__, "x", x.size(), model.nv);
  detail::checkSize(__func__, "out", out.size(), model.nv);
  int k = 0;
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    if (j.kind != JointKind::FreeFlyer) {
      out[j.idx_v] = scalar * x[j.idx_v];
      continue;
    }
    const Vec6 xi = x.segment<6>(j.idx_v);
    out.segment<6>(j.idx_v).noalias() = block(k++, j) * xi;
  }
}

// The free-flyer blocks of Dp^-T, Dp^T and Dm^T at nu = q1 (-) q0: Dp = Jlog6(nu) =
// Jexp6(nu)^-1 and Dm = -Jlog6(-nu).
Mat6 dq1InverseTransposeBlock(const Motion& nu) { return Jexp6(nu).transpose(); }
Mat6 dq1TransposeBlock(const Motion& nu) { return Jlog6(nu).transpose(); }
Mat6 dq0TransposeBlock(const Motion& nu) { return -Jlog6(-nu).transpose(); }

// out = B x for the block-diagonal B of a difference Jacobian at (q0, q1): `scalar` on 1-dof
// joints and block(nu) on each free-flyer, nu = q1 (-) q0 (the size checks name `function`).
template <typename Block>
void applyDifferenceBlocks(const char* function, const Model& model, ConstVecRef q0, ConstVecRef q1,
                           double scalar, ConstVecRef x, Eigen::Ref<VectorX> out, Block&& block) {
  detail::checkSize(function, "q0", q0.size(), model.nq);
  detail::checkSize(function, "q1", q1.size(), model.nq);
  applyBlockDiagonal(model, scalar, x, out, [&](int, const JointModel& j) {
    return block(freeFlyerDifference(q0, q1, j.idx_q));
  });
}

}  // namespace

void dDifferenceDq1InverseTransposeTimes(const Model& model, ConstVecRef q0, ConstVecRef q1,
                                         ConstVecRef x, Eigen::Ref<VectorX> out) {
  applyDifferenceBlocks(__func__, model, q0, q1, 1.0, x, out, dq1InverseTransposeBlock);
}

void dDifferenceDq1TransposeTimes(const Model& model, ConstVecRef q0, ConstVecRef q1,
                                  ConstVecRef x, Eigen::Ref<VectorX> out) {
  applyDifferenceBlocks(__func__, model, q0, q1, 1.0, x, out, dq1TransposeBlock);
}

void dDifferenceDq0TransposeTimes(const Model& model, ConstVecRef q0, ConstVecRef q1,
                                  ConstVecRef x, Eigen::Ref<VectorX> out) {
  applyDifferenceBlocks(__func__, model, q0, q1, -1.0, x, out, dq0TransposeBlock);
}

void computeDifferenceTangentMaps(const Model& model, ConstVecRef q0, ConstVecRef q1,
                                  DifferenceTangentMaps& maps) {
  detail::checkSize(__func__, "q0", q0.size(), model.nq);
  detail::checkSize(__func__, "q1", q1.size(), model.nq);
  size_t k = 0;
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    if (j.kind != JointKind::FreeFlyer) continue;
    if (maps.dm_t.size() <= k) {  // sized once: the same maps object serves many intervals
      maps.dm_t.resize(k + 1);
      maps.dp_inv_t.resize(k + 1);
    }
    const Motion nu = freeFlyerDifference(q0, q1, j.idx_q);
    maps.dm_t[k] = dq0TransposeBlock(nu);
    maps.dp_inv_t[k] = dq1InverseTransposeBlock(nu);
    ++k;
  }
}

void applyDq0Transpose(const Model& model, const DifferenceTangentMaps& maps, ConstVecRef x,
                       Eigen::Ref<VectorX> out) {
  applyBlockDiagonal(model, -1.0, x, out,
                     [&](int k, const JointModel&) -> const Mat6& { return maps.dm_t[k]; });
}

void applyDq1InverseTranspose(const Model& model, const DifferenceTangentMaps& maps,
                              ConstVecRef x, Eigen::Ref<VectorX> out) {
  applyBlockDiagonal(model, 1.0, x, out,
                     [&](int k, const JointModel&) -> const Mat6& { return maps.dp_inv_t[k]; });
}

}  // namespace idmpc
