// The inequality terms of docs/inequalities.md: values and Jacobians over z = [dq, v, a, u, f].

#include "idmpc/ocp/inequalities.hpp"

#include <cmath>
#include <memory>

#include "idmpc/error.hpp"
#include "idmpc/rbd/contact.hpp"

namespace idmpc {

namespace {

// The number of columns of z for a knot (KnotLayout) with the knot's own u and f.
int columns(const KnotPoint& x) {
  return KnotLayout(static_cast<int>(x.v.size()), static_cast<int>(x.u.size()), static_cast<int>(x.f.size())).size();
}

void checkJacobian(const KnotPoint& x, const Eigen::Ref<MatrixX>& J, int dim, const char* who) {
  if (J.rows() != dim || J.cols() != columns(x)) {
    fail(who, ": the Jacobian is ", J.rows(), " x ", J.cols(), ", expected ", dim, " x ", columns(x));
  }
}

}  // namespace

void InequalityConstraint::check(const Model&, int, int) const {}

std::vector<int> InequalityConstraint::support(const KnotLayout& layout) const {
  std::vector<int> all(static_cast<size_t>(layout.size()));
  for (int j = 0; j < layout.size(); ++j) all[static_cast<size_t>(j)] = j;
  return all;
}

namespace {

// The columns [begin, begin + n) of z.
std::vector<int> block(int begin, int n) {
  std::vector<int> cols;
  for (int j = 0; j < n; ++j) cols.push_back(begin + j);
  return cols;
}

}  // namespace

// ---- joint position limits

JointPositionLimits::JointPositionLimits(const Model& model, LimitRange range) : nq_(model.nq), nv_(model.nv) {
  const bool soft = range == LimitRange::Soft;
  for (int j = 1; j < model.nbodies; ++j) {
    const JointModel& jm = model.joints[j];
    if (jm.nv != 1) continue;
    const double lo = soft ? model.soft_lower_position_limit[jm.idx_q] : model.lower_position_limit[jm.idx_q];
    const double hi = soft ? model.soft_upper_position_limit[jm.idx_q] : model.upper_position_limit[jm.idx_q];
    if (std::isfinite(lo)) rows_.push_back({jm.idx_q, jm.idx_v, lo, 1.0});
    if (std::isfinite(hi)) rows_.push_back({jm.idx_q, jm.idx_v, hi, -1.0});
  }
}

void JointPositionLimits::check(const Model& model, int, int) const {
  if (model.nq != nq_ || model.nv != nv_) {
    fail("joint position limits: built for a model with nq = ", nq_, ", nv = ", nv_, ", used on one with nq = ",
         model.nq, ", nv = ", model.nv);
  }
}

void JointPositionLimits::value(const KnotPoint& x, Eigen::Ref<VectorX> g) const {
  for (size_t k = 0; k < rows_.size(); ++k) g[static_cast<Eigen::Index>(k)] = rows_[k].sign * (x.q[rows_[k].iq] - rows_[k].bound);
}

// A 1-dof joint's coordinate moves with its tangent coordinate: dq_j / d(dq)_j = 1.
void JointPositionLimits::jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const {
  checkJacobian(x, J, dim(), "JointPositionLimits::jacobian");
  J.setZero();
  for (size_t k = 0; k < rows_.size(); ++k) J(static_cast<Eigen::Index>(k), rows_[k].iv) = rows_[k].sign;
}

std::vector<int> JointPositionLimits::support(const KnotLayout& layout) const { return block(layout.q(), layout.nv); }

// ---- joint velocity limits

JointVelocityLimits::JointVelocityLimits(const Model& model) : nv_(model.nv) {
  for (int k = 0; k < model.nv; ++k) {
    if (std::isfinite(model.velocity_limit[k])) {
      dofs_.push_back(k);
      limit_.push_back(model.velocity_limit[k]);
    }
  }
}

void JointVelocityLimits::check(const Model& model, int, int) const {
  if (model.nv != nv_) fail("joint velocity limits: built for nv = ", nv_, ", used with nv = ", model.nv);
}

void JointVelocityLimits::value(const KnotPoint& x, Eigen::Ref<VectorX> g) const {
  for (size_t k = 0; k < dofs_.size(); ++k) {
    const double v = x.v[dofs_[k]];
    g[static_cast<Eigen::Index>(2 * k)] = limit_[k] - v;
    g[static_cast<Eigen::Index>(2 * k + 1)] = v + limit_[k];
  }
}

void JointVelocityLimits::jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const {
  checkJacobian(x, J, dim(), "JointVelocityLimits::jacobian");
  J.setZero();
  const int v0 = KnotLayout(nv_, 0, 0).v();
  for (size_t k = 0; k < dofs_.size(); ++k) {
    J(static_cast<Eigen::Index>(2 * k), v0 + dofs_[k]) = -1.0;
    J(static_cast<Eigen::Index>(2 * k + 1), v0 + dofs_[k]) = 1.0;
  }
}

std::vector<int> JointVelocityLimits::support(const KnotLayout& layout) const { return block(layout.v(), layout.nv); }

// ---- torque limits

TorqueLimits::TorqueLimits(const Model& model) : nv_(model.nv) {
  for (int k = 0; k < model.nactuated(); ++k) {
    const int dof = model.actuated_dofs[k];
    if (std::isfinite(model.effort_limit[dof])) {
      dofs_.push_back(dof);
      actuated_.push_back(k);
      limit_.push_back(model.effort_limit[dof]);
    }
  }
}

TorqueLimits::TorqueLimits(const Model& model, double limit) : nv_(model.nv) {
  if (!(limit > 0.0) || !std::isfinite(limit)) fail("torque limits: the limit must be positive and finite, got ", limit);
  for (int k = 0; k < model.nactuated(); ++k) {
    dofs_.push_back(model.actuated_dofs[k]);
    actuated_.push_back(k);
    limit_.push_back(limit);
  }
}

void TorqueLimits::check(const Model& model, int nu, int) const {
  if (model.nv != nv_) fail("torque limits: built for nv = ", nv_, ", used with nv = ", model.nv);
  if (nu != model.nv && nu != model.nactuated()) {
    fail("torque limits: u has ", nu, " entries; expected nv = ", model.nv, " (inverse dynamics) or nactuated = ",
         model.nactuated(), " (forward dynamics)");
  }
}

// Where dof k's torque is in x.u: all nv in the ID formulation, the actuated ones in the FD.
int TorqueLimits::index(const KnotPoint& x, size_t k) const {
  return x.u.size() == nv_ ? dofs_[k] : actuated_[k];
}

void TorqueLimits::value(const KnotPoint& x, Eigen::Ref<VectorX> g) const {
  for (size_t k = 0; k < dofs_.size(); ++k) {
    const double u = x.u[index(x, k)];
    g[static_cast<Eigen::Index>(2 * k)] = limit_[k] - u;
    g[static_cast<Eigen::Index>(2 * k + 1)] = u + limit_[k];
  }
}

void TorqueLimits::jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const {
  checkJacobian(x, J, dim(), "TorqueLimits::jacobian");
  J.setZero();
  const int u0 = KnotLayout(nv_, 0, 0).u();
  for (size_t k = 0; k < dofs_.size(); ++k) {
    J(static_cast<Eigen::Index>(2 * k), u0 + index(x, k)) = -1.0;
    J(static_cast<Eigen::Index>(2 * k + 1), u0 + index(x, k)) = 1.0;
  }
}

std::vector<int> TorqueLimits::support(const KnotLayout& layout) const { return block(layout.u(), layout.nu); }

// ---- contact forces

int pointContactSlot(const std::vector<Contact>& contacts, const std::string& frame, const char* who) {
  int slot = 0;
  for (const Contact& c : contacts) {
    if (c.frame == frame) {
      if (c.type != ContactType::Point) fail(who, ": the contact at '", frame, "' is a surface contact, not a point contact");
      return slot;
    }
    slot += contactDim(c.type);
  }
  fail(who, ": no declared contact at frame '", frame, "' (", contacts.size(), " contacts declared)");
}

InequalityConstraints contactForceTerms(const std::vector<Contact>& contacts, double mu) {
  InequalityConstraints terms;
  for (const Contact& c : contacts) {
    if (c.type != ContactType::Point) continue;
    terms.push_back(std::make_shared<FrictionCone>(contacts, c.frame, mu));
    terms.push_back(std::make_shared<UnilateralContactForce>(contacts, c.frame));
  }
  return terms;
}

namespace {

int forceSize(const std::vector<Contact>& contacts) {
  int n = 0;
  for (const Contact& c : contacts) n += contactDim(c.type);
  return n;
}

void checkForces(int nf_expected, int nf, const std::string& what) {
  if (nf != nf_expected) fail(what, ": built for ", nf_expected, " contact force entries, the stage has ", nf);
}

}  // namespace

UnilateralContactForce::UnilateralContactForce(const std::vector<Contact>& contacts, const std::string& frame)
    : frame_(frame), slot_(pointContactSlot(contacts, frame, "unilateral force")), nf_(forceSize(contacts)) {}

void UnilateralContactForce::check(const Model&, int, int nf) const { checkForces(nf_, nf, describe()); }

std::vector<int> UnilateralContactForce::support(const KnotLayout& layout) const {
  return block(layout.f() + slot_ + 2, 1);
}

void UnilateralContactForce::value(const KnotPoint& x, Eigen::Ref<VectorX> g) const { g[0] = x.f[slot_ + 2]; }

void UnilateralContactForce::jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const {
  checkJacobian(x, J, 1, "UnilateralContactForce::jacobian");
  J.setZero();
  J(0, columns(x) - nf_ + slot_ + 2) = 1.0;
}

FrictionCone::FrictionCone(const std::vector<Contact>& contacts, const std::string& frame, double mu,
                           FrictionConeForm form, int faces, double eps)
    : frame_(frame),
      slot_(pointContactSlot(contacts, frame, "friction cone")),
      nf_(forceSize(contacts)),
      mu_(mu),
      form_(form),
      faces_(faces),
      eps_(eps) {
  if (!(mu > 0.0) || !std::isfinite(mu)) fail("friction cone at '", frame, "': mu must be positive and finite, got ", mu);
  if (form == FrictionConeForm::Pyramid && faces < 3) {
    fail("friction cone at '", frame, "': a pyramid needs at least 3 faces, got ", faces);
  }
  if (form == FrictionConeForm::Smooth && (!(eps > 0.0) || !std::isfinite(eps))) {
    fail("friction cone at '", frame, "': eps must be positive and finite, got ", eps);
  }
  for (int k = 0; k < faces_ && form == FrictionConeForm::Pyramid; ++k) {
    const double th = 2.0 * M_PI * k / faces_;
    cos_.push_back(std::cos(th));
    sin_.push_back(std::sin(th));
  }
}

std::vector<int> FrictionCone::support(const KnotLayout& layout) const { return block(layout.f() + slot_, 3); }

void FrictionCone::check(const Model&, int, int nf) const { checkForces(nf_, nf, describe()); }

void FrictionCone::value(const KnotPoint& x, Eigen::Ref<VectorX> g) const {
  const double fx = x.f[slot_], fy = x.f[slot_ + 1], fz = x.f[slot_ + 2];
  if (form_ == FrictionConeForm::Smooth) {
    g[0] = mu_ * fz - std::sqrt(fx * fx + fy * fy + eps_ * eps_);
    return;
  }
  const double apothem = mu_ * std::cos(M_PI / faces_);
  for (int k = 0; k < faces_; ++k) g[k] = apothem * fz - (cos_[k] * fx + sin_[k] * fy);
}

void FrictionCone::jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const {
  checkJacobian(x, J, dim(), "FrictionCone::jacobian");
  J.setZero();
  const int c = columns(x) - nf_ + slot_;
  if (form_ == FrictionConeForm::Smooth) {
    const double fx = x.f[slot_], fy = x.f[slot_ + 1];
    const double n = std::sqrt(fx * fx + fy * fy + eps_ * eps_);
    J(0, c) = -fx / n;
    J(0, c + 1) = -fy / n;
    J(0, c + 2) = mu_;
    return;
  }
  const double apothem = mu_ * std::cos(M_PI / faces_);
  for (int k = 0; k < faces_; ++k) {
    J(k, c) = -cos_[k];
    J(k, c + 1) = -sin_[k];
    J(k, c + 2) = apothem;
  }
}

}  // namespace idmpc
