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
};

}  // namespace idmpc
