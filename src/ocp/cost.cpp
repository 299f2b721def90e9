#include "idmpc/ocp/cost.hpp"

#include "idmpc/error.hpp"
#include "idmpc/rbd/configuration.hpp"

namespace idmpc {

ConfigurationCost::ConfigurationCost(const Model& model, Weight W, Reference q_ref,
                                     ConfigurationError form)
    : model_(model), W_(std::move(W)), ref_(std::move(q_ref)), form_(form) {
  if (ref_.size() != model.nq) {
    fail("ConfigurationCost: reference has size ", ref_.size(), ", the model has nq = ", model.nq);
  }
  const int ne = form == ConfigurationError::Coordinates ? model.nq : model.nv;
  if (W_.size() != ne) {
    fail("ConfigurationCost: weight has size ", W_.size(), ", expected ", ne,
         form == ConfigurationError::Coordinates ? " (nq, coordinate form)" : " (nv, tangent form)");
  }
  qref_.resize(model.nq);
  e_.resize(ne);
  We_.resize(ne);
  tmp_.resize(model.nv);
}

void ConfigurationCost::check(const Model& model, int, int) const {
  if (&model != &model_) fail("ConfigurationCost: built for another model");
}

double ConfigurationCost::value(const KnotPoint& x) const {
  ref_.evaluate(x.t, qref_);
  if (form_ == ConfigurationError::Coordinates) {
    e_ = x.q - qref_;
  } else {
    difference(model_, qref_, x.q, e_);
  }
  return W_.halfQuadratic(e_);
}

void ConfigurationCost::addGradient(const KnotPoint& x, KnotGradient& g) const {
  ref_.evaluate(x.t, qref_);
  if (form_ == ConfigurationError::Coordinates) {
    e_ = x.q - qref_;
    W_.apply(e_, We_);
    coordinateGradientToTangent(model_, x.q, We_, tmp_);
  } else {
    difference(model_, qref_, x.q, e_);
    W_.apply(e_, We_);
    dDifferenceDq1TransposeTimes(model_, qref_, x.q, We_, tmp_);
  }
  g.q += tmp_;
}

QuadraticCost::QuadraticCost(KnotVariable variable, Weight W, Reference ref)
    : variable_(variable), W_(std::move(W)), ref_(std::move(ref)) {
  if (ref_.size() != 0 && ref_.size() != W_.size()) {
    fail("QuadraticCost: reference has size ", ref_.size(), " but the weight ", W_.size());
  }
  xref_ = VectorX::Zero(W_.size());
  e_.resize(W_.size());
  We_.resize(W_.size());
}

const VectorX& QuadraticCost::pick(const KnotPoint& x) const {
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

void QuadraticCost::check(const Model& model, int nu, int nf) const {
  const char* names[] = {"velocity", "acceleration", "torque", "force"};
  const int expected[] = {model.nv, model.nv, nu, nf};
  const int k = static_cast<int>(variable_);
  if (W_.size() != expected[k]) {
    fail("QuadraticCost on ", names[k], ": weight has size ", W_.size(), ", the problem has ",
         expected[k]);
  }
}

double QuadraticCost::value(const KnotPoint& x) const {
  if (ref_.size() != 0) ref_.evaluate(x.t, xref_);
  e_ = pick(x) - xref_;
  return W_.halfQuadratic(e_);
}

void QuadraticCost::addGradient(const KnotPoint& x, KnotGradient& g) const {
  if (ref_.size() != 0) ref_.evaluate(x.t, xref_);
  e_ = pick(x) - xref_;
  W_.apply(e_, We_);
  switch (variable_) {
    case KnotVariable::Velocity:
      g.v += We_;
      break;
    case KnotVariable::Acceleration:
      g.a += We_;
      break;
    case KnotVariable::Torque:
      g.u += We_;
      break;
    case KnotVariable::Force:
      g.f += We_;
      break;
  }
}

void CostSum::add(std::string name, std::shared_ptr<const CostTerm> term, double weight) {
  if (!term) fail("CostSum::add: term '", name, "' is null");
  for (const Entry& e : terms_) {
    if (e.name == name) fail("CostSum::add: a term named '", name, "' exists");
  }
  if (!(weight >= 0.0)) fail("CostSum::add: term '", name, "' has weight ", weight);
  terms_.push_back({std::move(name), std::move(term), weight});
}

double CostSum::value(const KnotPoint& x) const {
  double J = 0.0;
  for (const Entry& e : terms_) J += e.weight * e.term->value(x);
  return J;
}

void CostSum::addGradient(const KnotPoint& x, KnotGradient& g) const {
  for (const Entry& e : terms_) {
    if (e.weight == 1.0) {
      e.term->addGradient(x, g);
      continue;
    }
    scratch_.setZero();
    e.term->addGradient(x, scratch_);
    g.q += e.weight * scratch_.q;
    g.v += e.weight * scratch_.v;
    g.a += e.weight * scratch_.a;
    g.u += e.weight * scratch_.u;
    g.f += e.weight * scratch_.f;
  }
}

void CostSum::check(const Model& model, int nu, int nf, bool terminal) const {
  for (const Entry& e : terms_) {
    if (terminal && e.term->usesControls()) {
      fail("terminal cost term '", e.name, "' depends on a, u or f, which a terminal cost cannot");
    }
    e.term->check(model, nu, nf);
  }
  scratch_ = KnotGradient(model.nv, nu, nf);
}

}  // namespace idmpc

namespace idmpc {

bool CostSum::usesAcceleration() const {
  for (const Entry& e : terms_) {
    if (e.term->usesAcceleration()) return true;
  }
  return false;
}

bool CostSum::usesForces() const {
  for (const Entry& e : terms_) {
    if (e.term->usesForces()) return true;
  }
  return false;
}

}  // namespace idmpc

namespace idmpc {

bool CostSum::cloneInto(CostSum& out) const {
  out.terms_.clear();
  for (const Entry& e : terms_) {
    std::shared_ptr<CostTerm> c = e.term->clone();
    if (!c) return false;
    out.terms_.push_back({e.name, std::move(c), e.weight});
  }
  out.scratch_ = scratch_;
  return true;
}

}  // namespace idmpc
