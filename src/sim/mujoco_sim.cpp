#include "idmpc/sim/mujoco_sim.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>
#include <mujoco/mujoco.h>

#include "idmpc/error.hpp"
#include "idmpc/spatial/lie.hpp"

namespace idmpc {

namespace {

mjModel* loadFile(const std::string& path) {
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (m == nullptr) fail("MujocoSim: cannot load '", path, "': ", error);
  return m;
}

mjModel* loadText(const std::string& xml) {
  // MuJoCo 2.2.2 reads a model from memory through its virtual file system: the text becomes
  // a file of the VFS (an mjVFS is about 2 MB, so it lives on the heap).
  constexpr const char* kName = "idmpc_mjcf_text.xml";
  const auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (xml.empty() || xml.size() > static_cast<size_t>(std::numeric_limits<int>::max()) ||
      mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0) {
    mj_deleteVFS(vfs.get());
    fail("MujocoSim: cannot hold an MJCF text of ", xml.size(), " bytes");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), kName)], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(kName, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (m == nullptr) fail("MujocoSim: cannot load the MJCF text: ", error);
  return m;
}

}  // namespace

MujocoSim::MujocoSim(const Model& model, const std::string& mjcf_path, double timestep)
    : MujocoSim(model, loadFile(mjcf_path), "'" + mjcf_path + "'", timestep) {}

std::unique_ptr<MujocoSim> MujocoSim::fromMjcfText(const Model& model,
                                                   const std::string& xml,
                                                   double timestep) {
  return std::unique_ptr<MujocoSim>(new MujocoSim(model, loadText(xml), "the MJCF text", timestep));
}

MujocoSim::MujocoSim(const Model& model, mjModel_* m, const std::string& source, double timestep)
    : model_(model), m_(m) {
  if (!(timestep >= 0.0) || !std::isfinite(timestep)) {
    mj_deleteModel(m_);
    fail("MujocoSim: the timestep must be finite and > 0 (or 0 for the MJCF's), got ", timestep);
  }
  if (timestep > 0.0) m_->opt.timestep = timestep;
  d_ = mj_makeData(m_);
  try {
    mapJoints(source);
  } catch (...) {
    // The destructor does not run for a constructor that throws.
    mj_deleteData(d_);
    mj_deleteModel(m_);
    throw;
  }
  fromMujoco(q_, v_);
}

void MujocoSim::mapJoints(const std::string& source) {
  const Model& model = model_;
  if (m_->nv != model.nv || m_->nq != model.nq) {
    fail("MujocoSim: ", source, " has nq = ", m_->nq, ", nv = ", m_->nv,
         " but the model has nq = ", model.nq, ", nv = ", model.nv);
  }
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
    if (jid < 0) {
      fail("MujocoSim: ", source, " has no joint for '", model.joint_names[i], "'");
    }
    map_.push_back({j.idx_q, j.idx_v, j.nv, m_->jnt_qposadr[jid], m_->jnt_dofadr[jid],
                    j.kind == JointKind::FreeFlyer, model.passive_v[j.idx_v]});
  }
}

MujocoSim::~MujocoSim() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void MujocoSim::toMujoco(const VectorX& q, const VectorX& v) {
  for (const JointMap& j : map_) {
    if (j.free) {
      const Vec4 quat = q.segment<4>(j.idx_q + 3).normalized();
      const Mat3 R = quatToRotation(quat);
      for (int k = 0; k < 3; ++k) d_->qpos[j.mj_qpos + k] = q[j.idx_q + k];
      d_->qpos[j.mj_qpos + 3] = quat[3];
      for (int k = 0; k < 3; ++k) d_->qpos[j.mj_qpos + 4 + k] = quat[k];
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

void MujocoSim::fromMujoco(VectorX& q, VectorX& v) const {
  q.resize(model_.nq);
  v.resize(model_.nv);
  for (const JointMap& j : map_) {
    if (j.free) {
      for (int k = 0; k < 3; ++k) q[j.idx_q + k] = d_->qpos[j.mj_qpos + k];
      Vec4 quat(d_->qpos[j.mj_qpos + 4], d_->qpos[j.mj_qpos + 5], d_->qpos[j.mj_qpos + 6],
                d_->qpos[j.mj_qpos + 3]);
      quat.normalize();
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

void MujocoSim::reset(const VectorX& q, const VectorX& v) {
  if (q.size() != model_.nq || v.size() != model_.nv || !q.allFinite() || !v.allFinite()) {
    fail("MujocoSim::reset: need ", model_.nq, " + ", model_.nv, " finite entries");
  }
  mj_resetData(m_, d_);
  failure_.clear();
  toMujoco(q, v);
  mj_forward(m_, d_);
  fromMujoco(q_, v_);
}

void MujocoSim::forward() {
  mj_forward(m_, d_);
  fromMujoco(q_, v_);
}

void MujocoSim::step(const VectorX& tau, double dt) {
  if (tau.size() != model_.nv) {
    fail("MujocoSim::step: tau has ", tau.size(), " entries, nv = ", model_.nv);
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) fail("MujocoSim::step: dt must be > 0, got ", dt);
  const double steps = std::max(1.0, std::round(dt / m_->opt.timestep));
  if (steps > kMaxSubsteps) {
    fail("MujocoSim::step: dt = ", dt, " s needs ", steps, " steps of ", m_->opt.timestep,
         " s; one step takes at most ", kMaxSubsteps);
  }
  if (!tau.allFinite() && failure_.empty()) {
    failure_ = "MujocoSim: a non-finite torque at t = " + std::to_string(d_->time) +
               " s; the state is the last finite one";
  }
  if (!failure_.empty()) return;
  const VectorX& applied = saturate(tau, model_.passive_dofs);  // see Plant
  for (int k = 0; k < m_->nv; ++k) d_->qfrc_applied[k] = 0.0;
  for (const JointMap& j : map_) {
    if (j.free || j.passive) continue;
    d_->qfrc_applied[j.mj_dof] = applied[j.idx_v];
  }
  const int n = static_cast<int>(steps);
  for (int k = 0; k < n && failure_.empty(); ++k) {
    const double t = d_->time;  // MuJoCo's reset after a bad step zeroes the time
    applyWrenches();
    mj_step(m_, d_);
    checkWarnings(t);
  }
  fromMujoco(q_, v_);
}

void MujocoSim::applyWrenches() {
  for (int k = 0; k < 6 * m_->nbody; ++k) d_->xfrc_applied[k] = 0.0;
  for (const Window& w : wrenches_) {
    if (d_->time < w.wrench.t_begin || d_->time >= w.wrench.t_end) continue;
    for (int k = 0; k < 3; ++k) {
      d_->xfrc_applied[6 * w.body + k] += w.wrench.force[k];
      d_->xfrc_applied[6 * w.body + 3 + k] += w.wrench.torque[k];
    }
  }
}

void MujocoSim::checkWarnings(double t) {
  // MuJoCo counts each warning in mjData::warning; the ones below mean it has reset or
  // clamped the state, so nothing after them is the robot's motion.
  const std::pair<int, const char*> fatal[] = {
      {mjWARN_BADQACC, "MuJoCo: unstable simulation (bad acceleration), state reset by MuJoCo"},
      {mjWARN_BADQVEL, "MuJoCo: unstable simulation (bad velocity)"},
      {mjWARN_BADQPOS, "MuJoCo: unstable simulation (bad position)"},
      {mjWARN_BADCTRL, "MuJoCo: bad control input"},
  };
  for (const auto& [id, what] : fatal) {
    if (failure_.empty() && d_->warning[id].number > 0) {
      failure_ = std::string(what) + " in the step from t = " + std::to_string(t) + " s";
    }
  }
}

int MujocoSim::bodyId(const std::string& body) const {
  const int id = mj_name2id(m_, mjOBJ_BODY, body.c_str());
  if (id < 0) fail("MujocoSim: no body named '", body, "'");
  return id;
}

void MujocoSim::addExternalWrench(const ExternalWrench& wrench) {
  const int id = bodyId(wrench.body);
  if (!wrench.force.allFinite() || !wrench.torque.allFinite() || !std::isfinite(wrench.t_begin) ||
      !std::isfinite(wrench.t_end) || wrench.t_end < wrench.t_begin) {
    fail("MujocoSim::addExternalWrench on '", wrench.body,
         "': the force, torque and times must be finite and t_end >= t_begin");
  }
  wrenches_.push_back({id, wrench});
}

void MujocoSim::clearExternalWrenches() { wrenches_.clear(); }

void MujocoSim::scaleBodyMass(const std::string& body, double scale) {
  const int id = bodyId(body);
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    fail("MujocoSim::scaleBodyMass of '", body, "': the scale must be finite and > 0, got ", scale);
  }
  m_->body_mass[id] *= scale;
  for (int k = 0; k < 3; ++k) m_->body_inertia[3 * id + k] *= scale;
  recomputeConstants();
}

void MujocoSim::addPayload(const std::string& body, double mass, const Vec3& position) {
  const int id = bodyId(body);
  if (!(mass >= 0.0) || !std::isfinite(mass) || !position.allFinite()) {
    fail("MujocoSim::addPayload on '", body, "': the mass must be finite and >= 0 (got ", mass,
         ") and the position finite");
  }
  // MuJoCo keeps a body's inertia as its mass, its centre of mass ipos and principal moments
  // in the frame iquat (w, x, y, z), all in the body frame. The sum with the point mass, about
  // the new centre of mass c, then its principal axes (a right-handed frame).
  const double m0 = m_->body_mass[id], m = m0 + mass;
  const Vec3 c0 = Eigen::Map<const Vec3>(m_->body_ipos + 3 * id);
  const double* iq = m_->body_iquat + 4 * id;
  const Mat3 R0 = Quat(iq[0], iq[1], iq[2], iq[3]).normalized().toRotationMatrix();
  const Vec3 c = m > 0.0 ? Vec3((m0 * c0 + mass * position) / m) : c0;
  auto shift = [&c](double mk, const Vec3& p) {  // a point mass's inertia about c
    const Vec3 d = p - c;
    return Mat3(mk * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
  };
  const Vec3 d0 = Eigen::Map<const Vec3>(m_->body_inertia + 3 * id);
  const Mat3 I = R0 * d0.asDiagonal() * R0.transpose() + shift(m0, c0) + shift(mass, position);
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
  Mat3 axes = eig.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) *= -1.0;
  const Quat q(axes);
  m_->body_mass[id] = m;
  for (int k = 0; k < 3; ++k) {
    m_->body_ipos[3 * id + k] = c[k];
    m_->body_inertia[3 * id + k] = std::max(0.0, eig.eigenvalues()[k]);
  }
  const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
  std::copy(wxyz, wxyz + 4, m_->body_iquat + 4 * id);
  recomputeConstants();
}

void MujocoSim::recomputeConstants() {
  // mj_setConst recomputes what MuJoCo derives from the masses (subtree masses, ...) at the
  // model's reference pose, and leaves that pose in the data: keep the state around it.
  const std::vector<double> qpos(d_->qpos, d_->qpos + m_->nq), qvel(d_->qvel, d_->qvel + m_->nv);
  const double time = d_->time;
  mj_setConst(m_, d_);
  std::copy(qpos.begin(), qpos.end(), d_->qpos);
  std::copy(qvel.begin(), qvel.end(), d_->qvel);
  d_->time = time;
  mj_forward(m_, d_);
  fromMujoco(q_, v_);
}

double MujocoSim::bodyMass(const std::string& body) const { return m_->body_mass[bodyId(body)]; }

void MujocoSim::state(VectorX& q, VectorX& v) const { fromMujoco(q, v); }
double MujocoSim::time() const { return d_->time; }
double MujocoSim::timestep() const { return m_->opt.timestep; }

Vec3 MujocoSim::position(const std::string& name) const {
  int id = mj_name2id(m_, mjOBJ_SITE, name.c_str());
  if (id >= 0) return Vec3(d_->site_xpos[3 * id], d_->site_xpos[3 * id + 1], d_->site_xpos[3 * id + 2]);
  id = mj_name2id(m_, mjOBJ_BODY, name.c_str());
  if (id < 0) fail("MujocoSim: no site or body named '", name, "'");
  return Vec3(d_->xpos[3 * id], d_->xpos[3 * id + 1], d_->xpos[3 * id + 2]);
}

double MujocoSim::lowestCollisionPoint() const {
  double z = std::numeric_limits<double>::infinity();
  for (int g = 0; g < m_->ngeom; ++g) {
    if (m_->geom_contype[g] == 0 && m_->geom_conaffinity[g] == 0) continue;
    if (m_->geom_type[g] == mjGEOM_PLANE) continue;
    if (m_->geom_type[g] == mjGEOM_SPHERE) {
      z = std::min(z, d_->geom_xpos[3 * g + 2] - m_->geom_size[3 * g]);
    } else {
      z = std::min(z, d_->geom_xpos[3 * g + 2] - m_->geom_rbound[g]);
    }
  }
  return z;
}

}  // namespace idmpc
