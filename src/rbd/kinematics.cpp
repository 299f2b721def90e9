#include "idmpc/rbd/kinematics.hpp"

#include "checks.hpp"
#include "forward_pass.hpp"

namespace idmpc {

void forwardKinematics(const Model& model, Data& data, ConstVecRef q) {
  const detail::PassTag pass_tag(data, Data::kPlacements, q, true);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkRootQuaternion(__func__, model, q);
  kernels::localForwardPass<kernels::Order::Position, true, false>(
      model, data, q.data(), nullptr, nullptr, data.a, kernels::NoStep());
}

void forwardKinematics(const Model& model, Data& data, ConstVecRef q, ConstVecRef v) {
  const detail::PassTag pass_tag(data, Data::kPlacements | Data::kVelocities, q);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkRootQuaternion(__func__, model, q);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  kernels::localForwardPass<kernels::Order::Velocity, true, false>(
      model, data, q.data(), v.data(), nullptr, data.a, kernels::NoStep());
}

void forwardKinematics(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef a) {
  const detail::PassTag pass_tag(data,
                                 Data::kPlacements | Data::kVelocities | Data::kAccelerations, q);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkRootQuaternion(__func__, model, q);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "a", a.size(), model.nv);
  kernels::localForwardPass<kernels::Order::Acceleration, true, false>(
      model, data, q.data(), v.data(), a.data(), data.a, kernels::NoStep());
}

void updateFramePlacements(const Model& model, Data& data) {
  detail::requireHolds(__func__, data, Data::kPlacements);
  for (size_t k = 0; k < model.frames.size(); ++k) {
    const Frame& fr = model.frames[k];
    data.oMf[k] = fr.body > 0 ? data.oMi[fr.body] * fr.placement : fr.placement;
  }
}

SE3 framePlacement(const Model& model, const Data& data, int frame) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, Data::kPlacements);
  const Frame& fr = model.frames[frame];
  return fr.body > 0 ? data.oMi[fr.body] * fr.placement : fr.placement;
}

namespace {
// What frameAcceleration and frameClassicalAcceleration read: forwardKinematics with v and a.
constexpr unsigned kFrameMotions = Data::kPlacements | Data::kVelocities | Data::kAccelerations;

// A motion of the body (in body axes) re-expressed for the frame in the requested axes.
Motion expressBodyMotion(const Model& model, const Data& data, int frame, const Motion& m_body,
                         ReferenceFrame rf) {
  const Frame& fr = model.frames[frame];
  if (fr.body == 0) return Motion();
  const SE3& oMi = data.oMi[fr.body];
  switch (rf) {
    case ReferenceFrame::Local:
      return fr.placement.actInv(m_body);
    case ReferenceFrame::LocalWorldAligned: {
      const Vec3 w = oMi.R * m_body.w;
      const Vec3 v = oMi.R * (m_body.v + m_body.w.cross(fr.placement.p));
      return Motion(v, w);
    }
    case ReferenceFrame::World:
      return oMi.act(m_body);
  }
  return Motion();
}
}  // namespace

Motion frameVelocity(const Model& model, const Data& data, int frame, ReferenceFrame rf) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, Data::kPlacements | Data::kVelocities);
  return expressBodyMotion(model, data, frame, data.v[model.frames[frame].body], rf);
}

Motion frameAcceleration(const Model& model, const Data& data, int frame, ReferenceFrame rf) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, kFrameMotions);
  return expressBodyMotion(model, data, frame, data.a[model.frames[frame].body], rf);
}

Motion frameClassicalAcceleration(const Model& model, const Data& data, int frame,
                                  ReferenceFrame rf) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::requireHolds(__func__, data, kFrameMotions);
  const Frame& fr = model.frames[frame];
  if (fr.body == 0) return Motion();
  // In the frame's own axes: classical = spatial linear + w x v.
  const Motion vf = fr.placement.actInv(data.v[fr.body]);
  Motion af = fr.placement.actInv(data.a[fr.body]);
  af.v += vf.w.cross(vf.v);
  if (rf == ReferenceFrame::Local) return af;
  const Mat3 oRf = data.oMi[fr.body].R * fr.placement.R;
  return Motion(oRf * af.v, oRf * af.w);
}

void computeJointJacobians(const Model& model, Data& data, ConstVecRef q) {
  const detail::PassTag pass_tag(data, Data::kPlacements | Data::kJointJacobians, q, true);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkRootQuaternion(__func__, model, q);
  forwardKinematics(model, data, q);
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    const SE3& oMi = data.oMi[i];
    if (j.kind == JointKind::Revolute) {
      const Vec3 w = oMi.R * j.axis;
      data.J.col(j.idx_v).head<3>() = oMi.p.cross(w);
      data.J.col(j.idx_v).tail<3>() = w;
      continue;
    }
    for (int c = j.idx_v; c < j.idx_v + j.nv; ++c) {
      data.J.col(c) = oMi.act(Motion(model.motion_subspace.col(c))).toVector();
    }
  }
}

void getFrameJacobian(const Model& model, const Data& data, int frame, ReferenceFrame rf,
                      Eigen::Ref<Matrix6X> J) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  detail::checkSize(__func__, "J cols", J.cols(), model.nv);
  detail::requireHolds(__func__, data, Data::kPlacements | Data::kJointJacobians);
  J.setZero();
  const Frame& fr = model.frames[frame];
  if (fr.body == 0) return;
  const SE3 oMf = data.oMi[fr.body] * fr.placement;
  for (int b = fr.body; b > 0; b = model.parents[b]) {
    const JointModel& j = model.joints[b];
    for (int k = 0; k < j.nv; ++k) {
      const int col = j.idx_v + k;
      const Vec3 w = data.J.col(col).tail<3>();
      const Vec3 v0 = data.J.col(col).head<3>();
      switch (rf) {
        case ReferenceFrame::World:
          J.col(col) = data.J.col(col);
          break;
        case ReferenceFrame::LocalWorldAligned:
          J.col(col).head<3>() = v0 + w.cross(oMf.p);
          J.col(col).tail<3>() = w;
          break;
        case ReferenceFrame::Local:
          J.col(col).head<3>() = oMf.R.transpose() * (v0 + w.cross(oMf.p));
          J.col(col).tail<3>() = oMf.R.transpose() * w;
          break;
      }
    }
  }
}

void computeFrameJacobian(const Model& model, Data& data, ConstVecRef q, int frame,
                          ReferenceFrame rf, Eigen::Ref<Matrix6X> J) {
  detail::checkFrame(__func__, frame, static_cast<int>(model.frames.size()));
  computeJointJacobians(model, data, q);
  getFrameJacobian(model, data, frame, rf, J);
}

}  // namespace idmpc
