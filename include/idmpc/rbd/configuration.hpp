#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// q (+) v: the configuration reached from q by the constant velocity v in unit time
/// (on SE(3) for a free-flyer: M exp6(v), v in the local frame). q: nq, v: nv, out: nq.
void integrate(const Model& model, ConstVecRef q, ConstVecRef v, Eigen::Ref<VectorX> out);
VectorX integrate(const Model& model, ConstVecRef q, ConstVecRef v);

/// q1 (-) q0: the velocity v with q0 (+) v = q1 (log6(M0^-1 M1) for a free-flyer). out: nv.
void difference(const Model& model, ConstVecRef q0, ConstVecRef q1, Eigen::Ref<VectorX> out);
VectorX difference(const Model& model, ConstVecRef q0, ConstVecRef q1);

/// The neutral configuration: zeros, identity quaternions.
VectorX neutralConfiguration(const Model& model);

/// A random configuration: 1-dof joints uniform within their limits (limits wider than
/// [-pi, pi] for revolute or [-1, 1] for prismatic joints are clipped to those), free-flyer
/// positions uniform in [-1, 1]^3 and orientations uniform on SO(3).
VectorX randomConfiguration(const Model& model, std::mt19937& rng);

/// Normalises the quaternions of q in place.
void normalizeConfiguration(const Model& model, Eigen::Ref<VectorX> q);

/// The derivative of the coordinates q (+) d with respect to d at d = 0 (nq x nv): identity
/// rows for 1-dof joints; for a free-flyer, R on the position rows and
/// 1/2 [w E + [xyz]x ; -xyz^T] (times the angular part) on the quaternion rows.
/// Maps a gradient in coordinates g (nq) to the tangent gradient dqdd^T g.
void coordinateGradientToTangent(const Model& model, ConstVecRef q, ConstVecRef g,
                                 Eigen::Ref<VectorX> out);

/// Throws idmpc::Error naming the argument if x has the wrong size or a non-finite entry.
void checkVector(ConstVecRef x, Eigen::Index size, const char* what);

}  // namespace idmpc

namespace idmpc {

// Jacobians of integrate and difference in tangent coordinates (right perturbations
// q (+) eps e_k, the same as the derivatives of the dynamics). For vector-space joints they
// are +-identity blocks; for a free-flyer (SE(3), nu = v or the difference):
//   d (q (+) v) / d q = Ad(exp6(-v)),  d (q (+) v) / d v = Jexp6(v),
//   d (q1 (-) q0) / d q1 = Jlog6(nu),   d (q1 (-) q0) / d q0 = -Jlog6(-nu).
// J: nv x nv, overwritten.
void dIntegrateDq(const Model& model, ConstVecRef q, ConstVecRef v, Eigen::Ref<MatrixX> J);
void dIntegrateDv(const Model& model, ConstVecRef q, ConstVecRef v, Eigen::Ref<MatrixX> J);
void dDifferenceDq0(const Model& model, ConstVecRef q0, ConstVecRef q1, Eigen::Ref<MatrixX> J);
void dDifferenceDq1(const Model& model, ConstVecRef q0, ConstVecRef q1, Eigen::Ref<MatrixX> J);

// The products the costate recursion needs, block by block in O(nv), without nv x nv
// matrices: with Dp = d (q1 (-) q0)/d q1 and Dm = d (q1 (-) q0)/d q0,
//   out = Dp^-T x,  out = Dp^T x  and   out = Dm^T x.   x, out: nv (out may alias x).
void dDifferenceDq1InverseTransposeTimes(const Model& model, ConstVecRef q0, ConstVecRef q1,
                                         ConstVecRef x, Eigen::Ref<VectorX> out);
void dDifferenceDq1TransposeTimes(const Model& model, ConstVecRef q0, ConstVecRef q1, ConstVecRef x,
                                  Eigen::Ref<VectorX> out);
void dDifferenceDq0TransposeTimes(const Model& model, ConstVecRef q0, ConstVecRef q1, ConstVecRef x,
                                  Eigen::Ref<VectorX> out);

/// Dm^T and Dp^-T of one interval (q0, q1), computed once and applied many times (the
/// costate recursion applies them after stage evaluations that can run in parallel): the
/// 6x6 blocks of the free-flyer joints, in joint order; the other joints' blocks are -1 and 1.
struct DifferenceTangentMaps {
  std::vector<Mat6> dm_t, dp_inv_t;
};
void computeDifferenceTangentMaps(const Model& model, ConstVecRef q0, ConstVecRef q1,
                                  DifferenceTangentMaps& maps);
/// out = Dm^T x and out = Dp^-T x with the maps of an interval (x, out: nv; may alias).
void applyDq0Transpose(const Model& model, const DifferenceTangentMaps& maps, ConstVecRef x,
                       Eigen::Ref<VectorX> out);
void applyDq1InverseTranspose(const Model& model, const DifferenceTangentMaps& maps,
                              ConstVecRef x, Eigen::Ref<VectorX> out);

}  // namespace idmpc
