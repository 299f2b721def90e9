#pragma once

// The per-joint kernels shared by the algorithms (private to src/rbd). Each of the three
// joint types has a constant motion subspace S in its own frame, so a joint contributes
// (1) its placement X_J(q), (2) S qd, and (3) S^T f.

#include <cmath>

#include "idmpc/rbd/model.hpp"
#include "idmpc/spatial/force.hpp"
#include "idmpc/spatial/motion.hpp"
#include "idmpc/spatial/se3.hpp"

namespace idmpc {
namespace kernels {

/// Rotation about the unit axis a by the angle with cosine c and sine s.
inline Mat3 axisRotation(const Vec3& a, double c, double s) {
  const double t = 1.0 - c;
  Mat3 R;
  R(0, 0) = c + t * a.x() * a.x();
  R(1, 1) = c + t * a.y() * a.y();
  R(2, 2) = c + t * a.z() * a.z();
  const double txy = t * a.x() * a.y(), txz = t * a.x() * a.z(), tyz = t * a.y() * a.z();
  R(0, 1) = txy - s * a.z();
  R(1, 0) = txy + s * a.z();
  R(0, 2) = txz + s * a.y();
  R(2, 0) = txz - s * a.y();
  R(1, 2) = tyz - s * a.x();
  R(2, 1) = tyz + s * a.x();
  return R;
}

/// Rotation about the coordinate axis k (0: x, 1: y, 2: z).
inline Mat3 axisAlignedRotation(int k, double c, double s) {
  Mat3 R;
  switch (k) {
    case 0:
      R << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
      break;
    case 1:
      R << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
      break;
    default:
      R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
      break;
  }
  return R;
}

/// liMi = parentMjoint * X_J(q): body i in its parent.
inline SE3 bodyPlacement(const JointModel& j, const SE3& parentMjoint, const double* q) {
  switch (j.kind) {
    case JointKind::Revolute: {
      const double c = std::cos(q[j.idx_q]), s = std::sin(q[j.idx_q]);
      if (j.axis_index >= 0 && j.placement_rotation_identity) {
        return SE3(axisAlignedRotation(j.axis_index, c, s), parentMjoint.p);
      }
      const Mat3 Rj = axisRotation(j.axis, c, s);
      if (j.placement_rotation_identity) return SE3(Rj, parentMjoint.p);
      return SE3(parentMjoint.R * Rj, parentMjoint.p);
    }
    case JointKind::Prismatic:
      return SE3(parentMjoint.R, parentMjoint.p + parentMjoint.R * (j.axis * q[j.idx_q]));
    case JointKind::FreeFlyer: {
      const double* qq = q + j.idx_q;
      const Eigen::Map<const Quat> quat(qq + 3);  // Eigen stores quaternions x y z w
      const Vec3 p(qq[0], qq[1], qq[2]);
      if (j.placement_rotation_identity && parentMjoint.p.isZero(0.0)) {
        return SE3(quat.toRotationMatrix(), p);
      }
      return parentMjoint * SE3(quat.toRotationMatrix(), p);
    }
  }
  return parentMjoint;
}

/// X_J(q) of a 1-dof joint (revolute or prismatic) about or along the unit axis, with Eigen's
/// AngleAxis: for the model builders (a locked mimic joint of a URDF, lockJoints), which place
/// frames once; the sweeps use bodyPlacement.
inline SE3 jointTransform(JointKind kind, const Vec3& axis, double q) {
  if (kind == JointKind::Prismatic) return SE3(Mat3::Identity(), q * axis);
  return SE3(Eigen::AngleAxisd(q, axis).toRotationMatrix(), Vec3::Zero());
}

/// S qd for the joint's velocity components.
inline Motion jointMotion(const JointModel& j, const double* v) {
  switch (j.kind) {
    case JointKind::Revolute:
      return Motion(Vec3::Zero(), j.axis * v[j.idx_v]);
    case JointKind::Prismatic:
      return Motion(j.axis * v[j.idx_v], Vec3::Zero());
    case JointKind::FreeFlyer: {
      const double* vv = v + j.idx_v;
      return Motion(Vec3(vv[0], vv[1], vv[2]), Vec3(vv[3], vv[4], vv[5]));
    }
  }
  return Motion();
}

/// out[idx_v .. idx_v + nv) = S^T f.
inline void projectForce(const JointModel& j, const Force& f, double* out) {
  switch (j.kind) {
    case JointKind::Revolute:
      out[j.idx_v] = j.axis.dot(f.n);
      return;
    case JointKind::Prismatic:
      out[j.idx_v] = j.axis.dot(f.f);
      return;
    case JointKind::FreeFlyer: {
      double* o = out + j.idx_v;
      o[0] = f.f.x();
      o[1] = f.f.y();
      o[2] = f.f.z();
      o[3] = f.n.x();
      o[4] = f.n.y();
      o[5] = f.n.z();
      return;
    }
  }
}

/// The single column S of a 1-dof joint as a 6-vector (linear first).
inline Vec6 jointColumn(const JointModel& j) {
  Vec6 s = Vec6::Zero();
  if (j.kind == JointKind::Revolute) s.tail<3>() = j.axis;
  if (j.kind == JointKind::Prismatic) s.head<3>() = j.axis;
  return s;
}

/// Calls column(c) for every dof c that moves `body`: those of its joint and of its ancestors'
/// joints, the only columns a Jacobian of a frame on that body can have.
template <class Column>
inline void forEachDofToRoot(const Model& model, int body, Column&& column) {
  for (int b = body; b > 0; b = model.parents[b]) {
    const JointModel& j = model.joints[b];
    for (int c = j.idx_v; c < j.idx_v + j.nv; ++c) column(c);
  }
}

/// The 6x6 matrix of the motion transform parent -> child of liMi (the actInv action).
inline Mat6 actInvMatrix(const SE3& liMi) {
  Mat6 A;
  const Mat3 Rt = liMi.R.transpose();
  A.topLeftCorner<3, 3>() = Rt;
  A.topRightCorner<3, 3>() = -Rt * skew(liMi.p);
  A.bottomLeftCorner<3, 3>().setZero();
  A.bottomRightCorner<3, 3>() = Rt;
  return A;
}

}  // namespace kernels
}  // namespace idmpc
