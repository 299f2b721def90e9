// The residuals on kinematics: frame placement, translation and velocity, centre of mass.
// Each reads the stage's rigid-body pass (KnotPoint::data); the frame functions it calls
// check that the pass holds what they read (docs/conventions.md, call order).

#include <Eigen/Geometry>

#include "idmpc/error.hpp"
#include "idmpc/ocp/residual.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/spatial/lie.hpp"

namespace idmpc {

void placementToVector(const SE3& M, Eigen::Ref<VectorX> out) {
  if (out.size() != 7) fail("placementToVector: the output has ", out.size(), " entries, expected 7");
  out.head<3>() = M.p;
  out.tail<4>() = Eigen::Quaterniond(M.R).coeffs();  // x, y, z, w
}

VectorX placementToVector(const SE3& M) {
  VectorX x(7);
  placementToVector(M, x);
  return x;
}

SE3 placementFromVector(const Eigen::Ref<const VectorX>& x) {
  const Eigen::Quaterniond quat(x[6], x[3], x[4], x[5]);
  const double n = quat.norm();
  if (!(n > 1e-12)) fail("placementFromVector: the quaternion (", x.tail<4>().transpose(), ") is zero or not finite");
  return SE3(Eigen::Quaterniond(quat.coeffs() / n).toRotationMatrix(), x.head<3>());
}

namespace {

ResidualReads kinematicReads(bool columns) {
  ResidualReads r;
  r.q = true;
  r.v = columns;
  r.kinematics = true;
  r.kinematic_columns = columns;
  return r;
}

void checkReferenceSize(const Reference& ref, int n, const std::string& what) {
  if (ref.size() != n) fail(what, ": reference has size ", ref.size(), ", expected ", n);
}

// Scratch of the frame residuals: the reference and a frame Jacobian.
struct FrameData : ResidualData {
  FrameData(int dim, const KnotLayout& layout, int nref, int nv)
      : ResidualData(dim, layout),
        ref(VectorX::Zero(nref)),
        J6(Matrix6X::Zero(6, nv)),
        J6b(Matrix6X::Zero(6, nv)),
        J6c(Matrix6X::Zero(6, nv)),
        J6d(Matrix6X::Zero(6, nv)),
        tmp(VectorX::Zero(nv)) {}
  VectorX ref;
  Matrix6X J6, J6b, J6c, J6d;
  Mat6 Jlog = Mat6::Identity();
  VectorX tmp;
};

}  // namespace

FrameResidual::FrameResidual(const Model& model, const std::string& frame, Reference ref,
                             const char* kind, int ref_size, bool may_be_empty)
    : model_(model), frame_(model.frameIndex(frame)), ref_(std::move(ref)), kind_(kind) {
  if (!(may_be_empty && ref_.size() == 0)) checkReferenceSize(ref_, ref_size, describe());
}

std::string FrameResidual::describe() const {
  return std::string(kind_) + " '" + model_.frames[static_cast<size_t>(frame_)].name + "'";
}

void FrameResidual::check(const Model& model, int, int) const {
  if (&model != &model_) fail(describe(), ": built for another model");
}

// ---- frame placement: r = log6(M_ref^-1 oMf); dr = Jlog6(r) J_local dq (right perturbation).
// The reference is [p; quaternion x y z w].

FramePlacementResidual::FramePlacementResidual(const Model& model, const std::string& frame,
                                               Reference M_ref)
    : FrameResidual(model, frame, std::move(M_ref), "frame placement", 7) {}

FramePlacementResidual::FramePlacementResidual(const Model& model, const std::string& frame,
                                               const SE3& M_ref)
    : FramePlacementResidual(model, frame, Reference(placementToVector(M_ref))) {}

ResidualReads FramePlacementResidual::reads() const { return kinematicReads(false); }
std::unique_ptr<ResidualData> FramePlacementResidual::createData(const KnotLayout& layout) const {
  return std::make_unique<FrameData>(6, layout, 7, model_.nv);
}

void FramePlacementResidual::calc(const KnotPoint& x, ResidualData& d) const {
  auto& c = static_cast<FrameData&>(d);
  ref_.evaluate(x.t, c.ref);
  const Motion err = log6(placementFromVector(c.ref).actInv(framePlacement(model_, x.data, frame_)));
  c.r = err.toVector();
  c.Jlog = Jlog6(err);
}

void FramePlacementResidual::addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w,
                                    KnotGradient& g) const {
  auto& c = static_cast<FrameData&>(d);
  getFrameJacobian(model_, x.data, frame_, ReferenceFrame::Local, c.J6);
  const Vec6 wl = c.Jlog.transpose() * w.head<6>();
  g.q.noalias() += c.J6.transpose() * wl;
}

void FramePlacementResidual::calcJacobian(const KnotPoint& x, ResidualData& d) const {
  auto& c = static_cast<FrameData&>(d);
  getFrameJacobian(model_, x.data, frame_, ReferenceFrame::Local, c.J6);
  d.J.setZero();
  d.J.middleCols(0, model_.nv).noalias() = c.Jlog * c.J6;
}

// ---- frame translation: r = p - p_ref; dr = (J_local-world-aligned, linear rows) dq.

FrameTranslationResidual::FrameTranslationResidual(const Model& model, const std::string& frame,
                                                   Reference p_ref)
    : FrameResidual(model, frame, std::move(p_ref), "frame translation", 3) {}

ResidualReads FrameTranslationResidual::reads() const { return kinematicReads(false); }
std::unique_ptr<ResidualData> FrameTranslationResidual::createData(const KnotLayout& layout) const {
  return std::make_unique<FrameData>(3, layout, 3, model_.nv);
}

void FrameTranslationResidual::calc(const KnotPoint& x, ResidualData& d) const {
  auto& c = static_cast<FrameData&>(d);
  ref_.evaluate(x.t, c.ref);
  c.r = framePlacement(model_, x.data, frame_).p - c.ref;
}

void FrameTranslationResidual::addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w,
                                      KnotGradient& g) const {
  auto& c = static_cast<FrameData&>(d);
  getFrameJacobian(model_, x.data, frame_, ReferenceFrame::LocalWorldAligned, c.J6);
  g.q.noalias() += c.J6.topRows<3>().transpose() * w.head<3>();
}

void FrameTranslationResidual::calcJacobian(const KnotPoint& x, ResidualData& d) const {
  auto& c = static_cast<FrameData&>(d);
  getFrameJacobian(model_, x.data, frame_, ReferenceFrame::LocalWorldAligned, c.J6);
  d.J.setZero();
  d.J.middleCols(0, model_.nv) = c.J6.topRows<3>();
}

// ---- frame velocity in the frame's axes: r = V - V_ref, from the world pass's columns.

FrameVelocityResidual::FrameVelocityResidual(const Model& model, const std::string& frame,
                                             Reference V_ref)
    : FrameResidual(model, frame, std::move(V_ref), "frame velocity", 6, true) {}

ResidualReads FrameVelocityResidual::reads() const { return kinematicReads(true); }
std::unique_ptr<ResidualData> FrameVelocityResidual::createData(const KnotLayout& layout) const {
  return std::make_unique<FrameData>(6, layout, 6, model_.nv);
}

void FrameVelocityResidual::calc(const KnotPoint& x, ResidualData& d) const {
  auto& c = static_cast<FrameData&>(d);
  c.r = frameSurfaceVelocity(model_, x.data, frame_).toVector();
  if (ref_.size() != 0) {
    ref_.evaluate(x.t, c.ref);
    c.r -= c.ref;
  }
}

void FrameVelocityResidual::addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w,
                                   KnotGradient& g) const {
  auto& c = static_cast<FrameData&>(d);
  // The acceleration part (ca = 0) adds nothing; its output goes to scratch.
  c.tmp.setZero();
  frameSurfaceVjp(model_, x.data, frame_, w.head<6>(), 0.0, 1.0, 0.0, g.q, g.v, c.tmp);
}

void FrameVelocityResidual::calcJacobian(const KnotPoint& x, ResidualData& d) const {
  auto& c = static_cast<FrameData&>(d);
  frameSurfaceDerivatives(model_, x.data, frame_, c.J6, c.J6b, c.J6c, c.J6d);
  d.J.setZero();
  d.J.middleCols(0, model_.nv) = c.J6;
  d.J.middleCols(model_.nv, model_.nv) = c.J6b;
}

// ---- centre of mass: c = sum_i m_i c_i / M. Column k of dc/dq (dof k moving body b with the
// world motion S = (lin, ang) at the origin): (m_sub(b) lin + ang x mc_sub(b)) / M, with
// m_sub, mc_sub the mass and the first moment sum m_j c_j of b's subtree.

namespace {

struct ComData : ResidualData {
  ComData(const KnotLayout& layout, int nbodies)
      : ResidualData(3, layout), ref(VectorX::Zero(3)), mc(static_cast<size_t>(nbodies), Vec3::Zero()) {}
  VectorX ref;
  std::vector<Vec3> mc;  // subtree first moments, world axes, by calc
};

}  // namespace

CenterOfMassResidual::CenterOfMassResidual(const Model& model, Reference c_ref)
    : model_(model), ref_(std::move(c_ref)), subtree_mass_(static_cast<size_t>(model.nbodies), 0.0) {
  checkReferenceSize(ref_, 3, "CenterOfMassResidual");
  for (int i = model.nbodies - 1; i > 0; --i) {
    subtree_mass_[i] += model.inertias[i].m;
    if (model.parents[i] > 0) subtree_mass_[model.parents[i]] += subtree_mass_[i];
  }
  mass_ = model.totalMass();
  if (!(mass_ > 0.0)) fail("CenterOfMassResidual: the model has no mass");
}

ResidualReads CenterOfMassResidual::reads() const { return kinematicReads(false); }
void CenterOfMassResidual::check(const Model& model, int, int) const {
  if (&model != &model_) fail("CenterOfMassResidual: built for another model");
}
std::unique_ptr<ResidualData> CenterOfMassResidual::createData(const KnotLayout& layout) const {
  return std::make_unique<ComData>(layout, model_.nbodies);
}

void CenterOfMassResidual::calc(const KnotPoint& x, ResidualData& d) const {
  auto& c = static_cast<ComData&>(d);
  if ((x.data.holds & Data::kPlacements) == 0u) {
    fail("CenterOfMassResidual: the stage's data holds no body placements (oMi)");
  }
  for (int i = 1; i < model_.nbodies; ++i) {
    const SE3& oMi = x.data.oMi[i];
    c.mc[i] = oMi.R * model_.inertias[i].h + model_.inertias[i].m * oMi.p;
  }
  for (int i = model_.nbodies - 1; i > 0; --i) {
    if (model_.parents[i] > 0) c.mc[model_.parents[i]] += c.mc[i];
  }
  Vec3 total = Vec3::Zero();
  for (int i = 1; i < model_.nbodies; ++i) {
    if (model_.parents[i] == 0) total += c.mc[i];
  }
  ref_.evaluate(x.t, c.ref);
  c.r = total / mass_ - c.ref;
}

void CenterOfMassResidual::addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w,
                                  KnotGradient& g) const {
  auto& c = static_cast<ComData&>(d);
  if ((x.data.holds & Data::kJointJacobians) == 0u) {
    fail("CenterOfMassResidual: the stage's data holds no joint Jacobian");
  }
  const Vec3 wm = w.head<3>() / mass_;
  for (int k = 0; k < model_.nv; ++k) {
    const int b = model_.v_to_body[k];
    const auto S = x.data.J.col(k);
    g.q[k] += wm.dot(subtree_mass_[b] * S.head<3>() + S.tail<3>().cross(c.mc[b]));
  }
}

void CenterOfMassResidual::calcJacobian(const KnotPoint& x, ResidualData& d) const {
  auto& c = static_cast<ComData&>(d);
  if ((x.data.holds & Data::kJointJacobians) == 0u) {
    fail("CenterOfMassResidual: the stage's data holds no joint Jacobian");
  }
  d.J.setZero();
  for (int k = 0; k < model_.nv; ++k) {
    const int b = model_.v_to_body[k];
    const auto S = x.data.J.col(k);
    d.J.col(k) = (subtree_mass_[b] * S.head<3>() + S.tail<3>().cross(c.mc[b])) / mass_;
  }
}

}  // namespace idmpc
