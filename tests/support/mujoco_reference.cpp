#include "support/mujoco_reference.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "idmpc/rbd/builders.hpp"
#include "idmpc/spatial/lie.hpp"

namespace idmpc::test {

std::string chainMjcf(int n) {
  // Links of 1 m along local z, 0.1 x 0.1 m, 1 kg, uniform; hinges about y, gravity -z.
  const double i_long = (1.0 + 0.01) / 12.0, i_axial = 0.02 / 12.0;
  std::ostringstream os;
  os.precision(17);
  os << "<mujoco model='chain'><compiler angle='radian' inertiafromgeom='false'/>"
     << "<option gravity='0 0 -9.81'><flag contact='disable'/></option><worldbody>";
  for (int k = 1; k <= n; ++k) {
    os << "<body name='link" << k << "' pos='0 0 " << (k == 1 ? 0.0 : 1.0) << "'>"
       << "<joint name='joint" << k << "' type='hinge' axis='0 1 0' limited='false'/>"
       << "<inertial pos='0 0 0.5' mass='1' diaginertia='" << i_long << " " << i_long << " "
       << i_axial << "'/>";
  }
  os << "<site name='tip' pos='0 0 1'/>";
  for (int k = 1; k <= n; ++k) os << "</body>";
  os << "</worldbody></mujoco>";
  return os.str();
}

MjcfSource mjcfFor(const std::string& name) {
  if (name == "arm") return {chainMjcf(4), true};
  if (name.rfind("chain:", 0) == 0) {
    const int n = std::stoi(name.substr(6));
    return {chainMjcf(n), true};
  }
  if (name == "anymal") return {modelDirectory() + "/anymal/anymal.xml", false};
  if (name == "odd") return {modelDirectory() + "/test/odd_joints.xml", false};
  throw std::runtime_error("no MJCF for model " + name);
}

MujocoReference::MujocoReference(const Model& model, const MjcfSource& source) {
  char error[1000] = "";
  std::string path = source.path_or_text;
  if (source.is_text) {
    path = "/tmp/idmpc_test_" + std::to_string(::getpid()) + "_" +
           std::to_string(reinterpret_cast<std::uintptr_t>(this)) + ".xml";
    std::ofstream(path) << source.path_or_text;
  }
  m_ = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (source.is_text) std::remove(path.c_str());
  if (m_ == nullptr) throw std::runtime_error(std::string("MuJoCo: ") + error);
  m_->opt.disableflags |= mjDSBL_CONTACT;  // dynamics references only: no contacts
  d_ = mj_makeData(m_);
  nq_ = model.nq;
  nv_ = model.nv;
  if (m_->nv != model.nv) throw std::runtime_error("MuJoCo and idmpc disagree on nv");
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    int jid = -1;
    if (j.kind == JointKind::FreeFlyer) {
      for (int k = 0; k < m_->njnt; ++k) {
        if (m_->jnt_type[k] == mjJNT_FREE) jid = k;
      }
    } else {
      jid = mj_name2id(m_, mjOBJ_JOINT, model.joint_names[i].c_str());
    }
    if (jid < 0) throw std::runtime_error("MuJoCo has no joint " + model.joint_names[i]);
    map_.push_back({j.idx_q, j.idx_v, j.nv, m_->jnt_qposadr[jid], m_->jnt_dofadr[jid],
                    j.kind == JointKind::FreeFlyer});
  }
}

MujocoReference::~MujocoReference() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void MujocoReference::toMujoco(const VectorX& q, const VectorX& v) {
  for (const JointMap& j : map_) {
    if (j.free) {
      const Vec4 quat = q.segment<4>(j.idx_q + 3).normalized();
      const Mat3 R = quatToRotation(quat);
      for (int k = 0; k < 3; ++k) d_->qpos[j.mj_qpos + k] = q[j.idx_q + k];
      d_->qpos[j.mj_qpos + 3] = quat[3];
      d_->qpos[j.mj_qpos + 4] = quat[0];
      d_->qpos[j.mj_qpos + 5] = quat[1];
      d_->qpos[j.mj_qpos + 6] = quat[2];
      const Vec3 lin = R * v.segment<3>(j.idx_v);
      for (int k = 0; k < 3; ++k) {
        d_->qvel[j.mj_dof + k] = lin[k];
        d_->qvel[j.mj_dof + 3 + k] = v[j.idx_v + 3 + k];
      }
    } else {
      d_->qpos[j.mj_qpos] = q[j.idx_q];
      d_->qvel[j.mj_dof] = v[j.idx_v];
    }
  }
}

void MujocoReference::fromMujoco(VectorX& q, VectorX& v) const {
  q.resize(nq_);
  v.resize(nv_);
  for (const JointMap& j : map_) {
    if (j.free) {
      for (int k = 0; k < 3; ++k) q[j.idx_q + k] = d_->qpos[j.mj_qpos + k];
      const Vec4 quat(d_->qpos[j.mj_qpos + 4], d_->qpos[j.mj_qpos + 5], d_->qpos[j.mj_qpos + 6],
                      d_->qpos[j.mj_qpos + 3]);
      q.segment<4>(j.idx_q + 3) = quat;
      const Mat3 R = quatToRotation(quat);
      const Vec3 lin(d_->qvel[j.mj_dof], d_->qvel[j.mj_dof + 1], d_->qvel[j.mj_dof + 2]);
      v.segment<3>(j.idx_v) = R.transpose() * lin;
      for (int k = 0; k < 3; ++k) v[j.idx_v + 3 + k] = d_->qvel[j.mj_dof + 3 + k];
    } else {
      q[j.idx_q] = d_->qpos[j.mj_qpos];
      v[j.idx_v] = d_->qvel[j.mj_dof];
    }
  }
}

MatrixX MujocoReference::velocityMap() const {
  MatrixX P = MatrixX::Zero(nv_, nv_);
  for (const JointMap& j : map_) {
    if (j.free) {
      const Vec4 quat(d_->qpos[j.mj_qpos + 4], d_->qpos[j.mj_qpos + 5], d_->qpos[j.mj_qpos + 6],
                      d_->qpos[j.mj_qpos + 3]);
      P.block<3, 3>(j.mj_dof, j.idx_v) = quatToRotation(quat);
      P.block<3, 3>(j.mj_dof + 3, j.idx_v + 3).setIdentity();
    } else {
      P(j.mj_dof, j.idx_v) = 1.0;
    }
  }
  return P;
}

VectorX MujocoReference::inverseDynamics(const VectorX& q, const VectorX& v, const VectorX& a) {
  toMujoco(q, v);
  const MatrixX P = velocityMap();
  Eigen::Map<VectorX> qacc(d_->qacc, nv_);
  qacc = P * a;
  for (const JointMap& j : map_) {
    if (!j.free) continue;
    const Mat3 R = P.block<3, 3>(j.mj_dof, j.idx_v);
    qacc.segment<3>(j.mj_dof) += R * v.segment<3>(j.idx_v + 3).cross(v.segment<3>(j.idx_v));
  }
  mj_inverse(m_, d_);
  return P.transpose() * Eigen::Map<const VectorX>(d_->qfrc_inverse, nv_);
}

MatrixX MujocoReference::massMatrix(const VectorX& q) {
  toMujoco(q, VectorX::Zero(nv_));
  mj_forward(m_, d_);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(nv_, nv_);
  mj_fullM(m_, M.data(), d_->qM);
  const MatrixX P = velocityMap();
  return P.transpose() * M * P;
}

VectorX MujocoReference::bias(const VectorX& q, const VectorX& v) {
  toMujoco(q, v);
  mj_forward(m_, d_);
  // qfrc_bias is the force at qacc = 0; idmpc's a = 0 is qacc = offset (the free joint's
  // R (omega x v_lin)), so the bias in idmpc's layout is P^T (qfrc_bias + M offset).
  const MatrixX P = velocityMap();
  VectorX offset = VectorX::Zero(nv_);
  for (const JointMap& j : map_) {
    if (!j.free) continue;
    const Mat3 R = P.block<3, 3>(j.mj_dof, j.idx_v);
    offset.segment<3>(j.mj_dof) = R * v.segment<3>(j.idx_v + 3).cross(v.segment<3>(j.idx_v));
  }
  VectorX Moffset(nv_);
  mj_mulM(m_, d_, Moffset.data(), offset.data());
  return P.transpose() * (Eigen::Map<const VectorX>(d_->qfrc_bias, nv_) + Moffset);
}

VectorX MujocoReference::forwardDynamics(const VectorX& q, const VectorX& v, const VectorX& tau) {
  toMujoco(q, v);
  mj_kinematics(m_, d_);
  const MatrixX P = velocityMap();
  // tau = P^T tau_mj.
  Eigen::Map<VectorX>(d_->qfrc_applied, nv_) = P.transpose().lu().solve(tau);
  for (int k = 0; k < m_->nu; ++k) d_->ctrl[k] = 0.0;
  mj_forward(m_, d_);
  VectorX qacc = Eigen::Map<const VectorX>(d_->qacc, nv_);
  for (const JointMap& j : map_) {
    if (!j.free) continue;
    const Mat3 R = P.block<3, 3>(j.mj_dof, j.idx_v);
    qacc.segment<3>(j.mj_dof) -= R * v.segment<3>(j.idx_v + 3).cross(v.segment<3>(j.idx_v));
  }
  Eigen::Map<VectorX>(d_->qfrc_applied, nv_).setZero();
  return P.lu().solve(qacc);
}

VectorX MujocoReference::frameForcesGeneralized(const Model& model,
                                                const VectorX& q,
                                                const std::vector<FrameForce>& forces,
                                                const VectorX& f) {
  toMujoco(q, VectorX::Zero(nv_));
  mj_forward(m_, d_);
  VectorX qfrc = VectorX::Zero(nv_);
  int k = 0;
  for (const FrameForce& c : forces) {
    const std::string& name = model.frames[c.frame].name;
    const Vec3 point = position(name);
    const int body_of_frame = model.frames[c.frame].body;
    const int body = mj_name2id(m_, mjOBJ_BODY, model.body_names[body_of_frame].c_str());
    Vec3 force, torque = Vec3::Zero();
    if (c.type == ContactType::Point) {
      force = f.segment<3>(k);
      k += 3;
    } else {
      const Mat3 R = rotation(name);
      force = R * f.segment<3>(k);
      torque = R * f.segment<3>(k + 3);
      k += 6;
    }
    mj_applyFT(m_, d_, force.data(), torque.data(), point.data(), body, qfrc.data());
  }
  return velocityMap().transpose() * qfrc;
}

int MujocoReference::objectId(const std::string& name, int* type) const {
  int id = mj_name2id(m_, mjOBJ_SITE, name.c_str());
  if (id >= 0) {
    *type = mjOBJ_SITE;
    return id;
  }
  id = mj_name2id(m_, mjOBJ_BODY, name.c_str());
  *type = mjOBJ_BODY;
  return id;
}

bool MujocoReference::hasObject(const std::string& name) const {
  int type;
  return objectId(name, &type) >= 0;
}

void MujocoReference::update(const VectorX& q, const VectorX& v) {
  toMujoco(q, v);
  mj_forward(m_, d_);
}

Vec3 MujocoReference::position(const std::string& name) {
  int type;
  const int id = objectId(name, &type);
  const mjtNum* x = type == mjOBJ_SITE ? d_->site_xpos + 3 * id : d_->xpos + 3 * id;
  return Vec3(x[0], x[1], x[2]);
}

Mat3 MujocoReference::rotation(const std::string& name) {
  int type;
  const int id = objectId(name, &type);
  const mjtNum* x = type == mjOBJ_SITE ? d_->site_xmat + 9 * id : d_->xmat + 9 * id;
  Mat3 R;
  R << x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8];
  return R;
}

Motion MujocoReference::velocityWorldAligned(const std::string& name) {
  int type;
  const int id = objectId(name, &type);
  mjtNum res[6];
  // mjOBJ_BODY would give the velocity at the centre of mass; XBODY is the body frame.
  mj_objectVelocity(m_, d_, type == mjOBJ_BODY ? mjOBJ_XBODY : type, id, res, 0);
  return Motion(Vec3(res[3], res[4], res[5]), Vec3(res[0], res[1], res[2]));
}

Matrix6X MujocoReference::jacobianWorldAligned(const std::string& name) {
  int type;
  const int id = objectId(name, &type);
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jp(3, nv_), jr(3, nv_);
  if (type == mjOBJ_SITE) {
    mj_jacSite(m_, d_, jp.data(), jr.data(), id);
  } else {
    mj_jacBody(m_, d_, jp.data(), jr.data(), id);
  }
  Matrix6X J(6, nv_);
  J.topRows<3>() = jp;
  J.bottomRows<3>() = jr;
  return J * velocityMap();
}

}  // namespace idmpc::test
