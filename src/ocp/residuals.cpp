// The residuals on knot variables: configuration, and v, a, u, f against references.

#include "idmpc/error.hpp"
#include "idmpc/ocp/residual.hpp"
#include "idmpc/rbd/configuration.hpp"

namespace idmpc {

ResidualReads& ResidualReads::operator|=(const ResidualReads& o) {
  q = q || o.q;
  v = v || o.v;
  a = a || o.a;
  u = u || o.u;
  f = f || o.f;
  kinematics = kinematics || o.kinematics;
  kinematic_columns = kinematic_columns || o.kinematic_columns;
  return *this;
}

ResidualData::ResidualData(int dim, const KnotLayout& layout)
    : r(VectorX::Zero(dim)),
      J(MatrixX::Zero(dim, layout.size())),
      g(layout.nv, layout.nu, layout.nf),
      e(VectorX::Zero(dim)) {}

void Residual::check(const Model&, int, int) const {}

std::unique_ptr<ResidualData> Residual::createData(const KnotLayout& layout) const {
  return std::make_unique<ResidualData>(dim(), layout);
}

// Row k of dr/dz is (dr/dz)^T e_k: one vector-Jacobian product per row.
void Residual::calcJacobian(const KnotPoint& x, ResidualData& d) const {
  const int nv = d.g.q.size(), nu = d.g.u.size(), nf = d.g.f.size();
  const KnotLayout L(nv, nu, nf);
  for (int k = 0; k < dim(); ++k) {
    d.e.setZero();
    d.e[k] = 1.0;
    d.g.setZero();
    addVjp(x, d, d.e, d.g);
    d.J.row(k).segment(L.q(), nv) = d.g.q.transpose();
    d.J.row(k).segment(L.v(), nv) = d.g.v.transpose();
    d.J.row(k).segment(L.a(), nv) = d.g.a.transpose();
    d.J.row(k).segment(L.u(), nu) = d.g.u.transpose();
    d.J.row(k).segment(L.f(), nf) = d.g.f.transpose();
  }
}

namespace {

struct ConfigurationData : ResidualData {
  ConfigurationData(int dim, const KnotLayout& layout, int nq, int nv)
      : ResidualData(dim, layout), q_ref(VectorX::Zero(nq)), tmp(VectorX::Zero(nv)) {}
  VectorX q_ref, tmp;
};

}  // namespace

ConfigurationResidual::ConfigurationResidual(const Model& model, Reference q_ref,
                                             ConfigurationError form)
    : model_(model), ref_(std::move(q_ref)), form_(form) {
  if (ref_.size() != model.nq) {
    fail("ConfigurationResidual: reference has size ", ref_.size(), ", the model has nq = ", model.nq);
  }
}

ResidualReads ConfigurationResidual::reads() const {
  ResidualReads r;
  r.q = true;
  return r;
}

void ConfigurationResidual::check(const Model& model, int, int) const {
  if (&model != &model_) fail("ConfigurationResidual: built for another model");
}

std::unique_ptr<ResidualData> ConfigurationResidual::createData(const KnotLayout& layout) const {
  return std::make_unique<ConfigurationData>(dim(), layout, model_.nq, model_.nv);
}

void ConfigurationResidual::calc(const KnotPoint& x, ResidualData& d) const {
  auto& c = static_cast<ConfigurationData&>(d);
  ref_.evaluate(x.t, c.q_ref);
  if (form_ == ConfigurationError::Coordinates) {
    c.r = x.q - c.q_ref;
  } else {
    difference(model_, c.q_ref, x.q, c.r);
  }
}

void ConfigurationResidual::addVjp(const KnotPoint& x, ResidualData& d, const VectorX& w,
                                   KnotGradient& g) const {
  auto& c = static_cast<ConfigurationData&>(d);
  if (form_ == ConfigurationError::Coordinates) {
    coordinateGradientToTangent(model_, x.q, w, c.tmp);
  } else {
    dDifferenceDq1TransposeTimes(model_, c.q_ref, x.q, w, c.tmp);
  }
  g.q += c.tmp;
}

VariableResidual::VariableResidual(KnotVariable variable, int size, Reference ref)
    : variable_(variable), size_(size), ref_(std::move(ref)) {
  if (size < 0) fail("VariableResidual: negative size ", size);
  if (ref_.size() != 0 && ref_.size() != size) {
    fail("VariableResidual on ", describe(), ": reference has size ", ref_.size(), ", the residual ", size);
  }
}

std::string VariableResidual::describe() const {
  const char* names[] = {"velocity", "acceleration", "torque", "force"};
  return names[static_cast<int>(variable_)];
}

ResidualReads VariableResidual::reads() const {
  ResidualReads r;
  r.v = variable_ == KnotVariable::Velocity;
  r.a = variable_ == KnotVariable::Acceleration;
  r.u = variable_ == KnotVariable::Torque;
  r.f = variable_ == KnotVariable::Force;
  return r;
}

void VariableResidual::check(const Model& model, int nu, int nf) const {
  const int expected[] = {model.nv, model.nv, nu, nf};
  const int n = expected[static_cast<int>(variable_)];
  if (size_ != n) fail("VariableResidual on ", describe(), ": size ", size_, ", the problem has ", n);
}

const VectorX& VariableResidual::pick(const KnotPoint& x) const {
  switch (variable_) {
    case KnotVariable::Velocity:
      return x.v;
    case KnotVariable::Acceleration:
      return x.a;
    case KnotVariable::Torque:
      return x.u;
    case KnotVariable::Force:
      return x.f;
  }
  return x.v;
}

void VariableResidual::calc(const KnotPoint& x, ResidualData& d) const {
  if (ref_.size() == 0) {
    d.r = pick(x);
    return;
  }
  ref_.evaluate(x.t, d.e);
  d.r = pick(x) - d.e;
}

void VariableResidual::addVjp(const KnotPoint&, ResidualData&, const VectorX& w,
                              KnotGradient& g) const {
  switch (variable_) {
    case KnotVariable::Velocity:
      g.v += w;
      break;
    case KnotVariable::Acceleration:
      g.a += w;
      break;
    case KnotVariable::Torque:
      g.u += w;
      break;
    case KnotVariable::Force:
      g.f += w;
      break;
  }
}

void VariableResidual::calcJacobian(const KnotPoint&, ResidualData& d) const {
  const KnotLayout L(d.g.q.size(), d.g.u.size(), d.g.f.size());
  const int offsets[] = {L.v(), L.a(), L.u(), L.f()};
  d.J.setZero();
  d.J.middleCols(offsets[static_cast<int>(variable_)], size_).setIdentity();
}

}  // namespace idmpc
