#pragma once

#include <vector>

#include "idmpc/rbd/model.hpp"
#include "idmpc/spatial/force.hpp"
#include "idmpc/spatial/inertia.hpp"
#include "idmpc/spatial/motion.hpp"
#include "idmpc/spatial/se3.hpp"

namespace idmpc {

/// The workspace of the rigid-body algorithms for one Model, one thread. Every buffer is
/// sized here; the algorithms never allocate. Each field has one meaning and one frame, whatever
/// algorithm wrote it (docs/conventions.md, "The fields of Data"): quantities of body i are in
/// body i's frame unless their name starts with `o` (world frame: at the world origin, in world
/// axes); computeMinverse works in world axes in its own sub-workspace, `minv`.
struct Data {
  explicit Data(const Model& model);

  // Kinematics (body frames; oMi, oMf in the world).
  std::vector<SE3> liMi;    // body i in its parent
  std::vector<SE3> oMi;     // body i in the world
  std::vector<Motion> v;    // spatial velocity of body i
  std::vector<Motion> a;    // spatial acceleration of body i without gravity (forwardKinematics)
  std::vector<Motion> a_gf;  // spatial acceleration of body i with gravity (a - g; rnea, aba)
  std::vector<SE3> oMf;     // frame placements (updateFramePlacements)

  // Dynamics (body frames).
  std::vector<Force> f;          // body forces (rnea), summed into the subtree forces
  std::vector<Force> fext;       // external forces on body i
  std::vector<Mat6> Yaba;        // articulated-body inertias IA (aba, minvTimes)
  std::vector<Force> pA;         // articulated bias forces (aba)
  std::vector<Motion> c;         // velocity-product accelerations v_i x (S_i qd_i) (aba)
  Matrix6X U;                    // IA S per v column (aba, minvTimes)
  Matrix6X Dinv;                 // (S^T U)^-1 per joint, in rows 0..nv_j-1 of the joint columns
  VectorX u;                     // tau - S^T pA per v

  VectorX tau;   // rnea output
  VectorX ddq;   // aba output (M^-1 w after minvTimes)
  VectorX nle;   // nonlinear effects C(q, v) v + g(q)
  VectorX g;     // gravity term g(q)
  MatrixX M;     // joint-space inertia (crba, computeRneaDerivatives)
  MatrixX Minv;  // its inverse (computeMinverse)

  std::vector<Inertia> Ycrb;     // composite rigid-body inertias, world axes (crba, derivatives)
  Matrix6X Fcrb;                 // crba: forces of subtree columns (6 x nv, world)
  Matrix6X J;                    // joint Jacobian columns: world motion subspaces (6 x nv)
  VectorX tmp_nv;

  /// computeMinverse's own workspace, in world axes (Carpentier 2018's recursions).
  struct MinvWorkspace {
    std::vector<Mat6> oYaba;       // articulated-body inertias
    Matrix6X oU;                   // oYaba S per v column
    Matrix6X oDinv;                // (S^T U)^-1 per joint, as Dinv
    std::vector<Matrix6X> F;       // per-body 6 x nv blocks: subtree forces, then accelerations
  } minv;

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
  VectorX vjp_dq, vjp_dv, vjp_da;
  VectorX tmp2_nv;
  // M^-1 w on the articulated-body factorisation (minvTimesAfterAba) and the vector-Jacobian
  // products rneaVjp and abaVjpAfterAba, in body frames.
  VectorX aba_v;                 // the v of the last aba() call
  std::vector<Force> pB;         // articulated bias forces of the M^-1 w sweep
  VectorX uB;                    // w - S^T pB per v
  Matrix6X Ubar;                 // U of each 1-dof joint in its parent's frame (liMi.act(U))
  VectorX minv_w;                // M^-1 w
  std::vector<Motion> lsigma;    // sum over ancestors-or-self of S_j z_j (z: the cotangent)
  std::vector<Force> leta;       // subtree sums of Y_i sigma_i (rneaVjp)
  std::vector<Vec3> lbeta;       // subtree sums of B_i^T sigma_i (pure moments)
  std::vector<Vec3> lomega;      // subtree sums of the point-force moments W^T sigma

  /// What the data holds for the functions that read another algorithm's results (the frame
  /// functions, rneaVjp, minvTimesAfterAba, abaVjpAfterAba, worldMotionsFromLocal): each
  /// algorithm sets, when it returns, the bits of what it has left valid, and a reader whose
  /// bits are missing throws idmpc::Error instead of reading stale or other-frame data. Which
  /// algorithm leaves which bit: docs/conventions.md, "Call order".
  enum Holds : unsigned {
    kPlacements = 1u << 0,        // oMi (liMi is written by every pass)
    kVelocities = 1u << 1,        // v
    kAccelerations = 1u << 2,     // a
    kJointJacobians = 1u << 3,    // J
    kWorldMotions = 1u << 4,      // ov, oa, oa_gf
    kWorldColumns = 1u << 5,      // dVdq, dAdq, dAdq_nog, dAdv
    kRneaPass = 1u << 6,          // a_gf, the subtree forces f and tau of rnea()
    kAbaFactorisation = 1u << 7,  // Yaba, U, Dinv of aba() or minvTimes(): M^-1 at q
    kAbaDynamics = 1u << 8,       // c, a_gf, pA, ddq, aba_v of aba(): FD at (q, v, tau)
    kFrameForces = 1u << 9,       // that rnea or aba pass had frame forces (fext)
  };
  unsigned holds = 0;
  VectorX placed_q;  // the q of the last algorithm that set holds
};

}  // namespace idmpc
