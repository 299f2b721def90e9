#pragma once

#include <vector>

#include "idmpc/rbd/model.hpp"
#include "idmpc/spatial/force.hpp"
#include "idmpc/spatial/inertia.hpp"
#include "idmpc/spatial/motion.hpp"
#include "idmpc/spatial/se3.hpp"

namespace idmpc {

/// The workspace of the rigid-body algorithms for one Model, one thread. Every buffer is
/// sized here; the algorithms never allocate. Quantities of body i are expressed in body i's
/// frame unless their name starts with `o` (world frame).
struct Data {
  explicit Data(const Model& model);

  // Kinematics.
  std::vector<SE3> liMi;    // body i in its parent
  std::vector<SE3> oMi;     // body i in the world
  std::vector<Motion> v;    // spatial velocity of body i
  std::vector<Motion> a;    // spatial acceleration of body i (without gravity)
  std::vector<Motion> a_gf;  // spatial acceleration of body i with gravity (a - g)
  std::vector<SE3> oMf;     // frame placements (updateFramePlacements)

  // Dynamics.
  std::vector<Force> f;          // body forces (RNEA), later the subtree forces
  std::vector<Force> fext;       // external forces on body i, in body i's frame
  std::vector<Inertia> Ycrb;     // composite rigid-body inertias (CRBA)
  std::vector<Mat6> Yaba;        // articulated-body inertias (ABA, Minv)
  std::vector<Force> pA;         // articulated bias forces (ABA)
  std::vector<Motion> c;         // velocity-product accelerations v x (S qd) (ABA)
  Matrix6X U;                    // Yaba S per v column
  Matrix6X Dinv;                 // (S^T U)^-1 per joint, in rows 0..nv_j-1 of the joint columns
  VectorX u;                     // tau - S^T pA per v

  VectorX tau;   // RNEA output
  VectorX ddq;   // ABA output
  VectorX nle;   // nonlinear effects C(q, v) v + g(q)
  VectorX g;     // gravity term g(q)
  MatrixX M;     // joint-space inertia (CRBA): the upper triangle, then symmetrised
  MatrixX Minv;  // its inverse (computeMinverse)

  Matrix6X Fcrb;                 // CRBA: forces of subtree columns (6 x nv)
  std::vector<Matrix6X> Fminv;   // Minv: per-body 6 x nv blocks
  Matrix6X Ftmp;                 // Minv: a 6 x nv scratch block
  Matrix6X J;                    // frame Jacobian workspace (6 x nv)
  VectorX tmp_nv;

  // Derivatives (world frame: spatial quantities at the world origin, world axes).
  std::vector<Motion> ov;        // body velocities
  std::vector<Motion> oa_gf;     // body accelerations with gravity (the base accelerates by -g)
  std::vector<Motion> oa;        // body accelerations without gravity
  std::vector<Inertia> oY;       // body inertias
  std::vector<Force> oh;         // body momenta oY ov
  std::vector<Force> oF;         // subtree forces (body forces minus external forces)
  std::vector<Mat6> oBc;         // subtree sums of d(f)/d(v) operators (v x* Y - Y v x + h-cross)
  std::vector<Mat6> oWc;         // subtree sums of the world-aligned point-force correction
  std::vector<Force> ofext;      // external forces on each body (world)
  Matrix6X dVdq;                 // per column c: v_parent x S_c
  Matrix6X dAdq;                 // per column c: a_gf_parent x S_c + v_parent x dVdq_c
  Matrix6X dAdv;                 // per column c: (v_i + v_parent) x S_c
  Matrix6X dAdq_nog;             // dAdq without gravity (kinematics derivatives)
  MatrixX dtau_dq;               // d rnea / d q (nv x nv, tangent coordinates)
  MatrixX dtau_dv;               // d rnea / d v
  MatrixX ddq_dq;                // d aba / d q
  MatrixX ddq_dv;                // d aba / d v
  // Vector-Jacobian products through RNEA.
  std::vector<Motion> sigma;     // sum over ancestors-or-self of S_j w_j
  std::vector<Force> eta;        // subtree sums of oY_i sigma_i
  std::vector<Force> beta;       // subtree sums of B_i^T sigma_i
  std::vector<Force> omega;      // subtree sums of the point-force correction W^T sigma
  VectorX vjp_dq, vjp_dv, vjp_da;
  VectorX tmp2_nv;
  // M^-1 w on the articulated-body factorisation of aba() (minvTimesAfterAba, abaAndMinvTimes)
  // and the local-frame products (abaVjpAfterAba, abaVjp, rneaWithVjpLocal), in body frames.
  VectorX aba_v;                 // the v of the last aba() call
  std::vector<Force> pB;         // articulated bias forces of the M^-1 w sweep
  VectorX uB;                    // w - S^T pB per v
  Matrix6X Ubar;                 // U of each 1-dof joint in its parent's frame (liMi.act(U))
  VectorX minv_w;                // M^-1 w
  std::vector<Motion> lsigma;    // sum over ancestors-or-self of S_j z_j (z: the cotangent)
  std::vector<Force> leta;       // subtree sums of Y_i sigma_i (rneaWithVjpLocal)
  std::vector<Vec3> lbeta;       // subtree sums of B_i^T sigma_i (pure moments)
  std::vector<Vec3> lomega;      // subtree sums of the point-force moments W^T sigma

  /// Which kind of algorithm wrote this data last. minvTimesAfterAba and abaVjpAfterAba read
  /// the articulated-body factorisation (local axes) and the local quantities that aba(),
  /// minvTimes(), abaAndMinvTimes() and abaVjp() leave; any other algorithm in between
  /// (computeMinverse and computeAbaDerivatives keep the factorisation in world axes) makes
  /// them throw idmpc::Error instead of returning a silently wrong product.
  enum class Pass : unsigned char { None, Aba, Other };
  Pass last_pass = Pass::None;
};

}  // namespace idmpc
