#include "idmpc/ocp/cost.hpp"

#include <cmath>

#include "idmpc/error.hpp"

namespace idmpc {

double QuadraticActivation::value(const VectorX& r, VectorX& g) const {
  W_.apply(r, g);
  return 0.5 * r.dot(g);
}

void QuadraticActivation::addHessian(const VectorX&, double scale, Eigen::Ref<MatrixX> H) const {
  W_.addTo(H, scale);
}

void CostSum::add(std::string name, std::shared_ptr<const Residual> residual, Weight W,
                  double weight) {
  add(std::move(name), std::move(residual), std::make_shared<QuadraticActivation>(std::move(W)), weight);
}

void CostSum::add(std::string name, std::shared_ptr<const Residual> residual,
                  std::shared_ptr<const Activation> activation, double weight) {
  if (!residual) fail("CostSum::add: term '", name, "' has no residual");
  if (!activation) fail("CostSum::add: term '", name, "' has no activation");
  for (const Entry& e : terms_) {
    if (e.name == name) fail("CostSum::add: a term named '", name, "' exists");
  }
  if (!(weight >= 0.0) || !std::isfinite(weight)) {
    fail("CostSum::add: term '", name, "' has weight ", weight, " (must be finite and >= 0)");
  }
  if (activation->dim() != residual->dim()) {
    fail("CostSum::add: term '", name, "': the weight (activation) has size ", activation->dim(), ", the ",
         residual->describe(), " residual ", residual->dim());
  }
  terms_.push_back({std::move(name), std::move(residual), std::move(activation), weight});
}

CostData CostSum::createData(const KnotLayout& layout) const {
  CostData d;
  d.terms.reserve(terms_.size());
  for (const Entry& e : terms_) {
    const int n = e.residual->dim();
    CostData::Term t;
    t.residual = e.residual->createData(layout);
    t.grad = VectorX::Zero(n);
    t.hess = MatrixX::Zero(n, n);
    t.JtH = MatrixX::Zero(layout.size(), n);
    d.terms.push_back(std::move(t));
  }
  return d;
}

double CostSum::value(const KnotPoint& x, CostData& d) const {
  double J = 0.0;
  for (size_t k = 0; k < terms_.size(); ++k) {
    const Entry& e = terms_[k];
    CostData::Term& t = d.terms[k];
    e.residual->calc(x, *t.residual);
    J += e.weight * e.activation->value(t.residual->r, t.grad);
  }
  return J;
}

void CostSum::addGradient(const KnotPoint& x, CostData& d, KnotGradient& g) const {
  for (size_t k = 0; k < terms_.size(); ++k) {
    const Entry& e = terms_[k];
    CostData::Term& t = d.terms[k];
    e.residual->calc(x, *t.residual);
    e.activation->gradient(t.residual->r, t.grad);
    if (e.weight != 1.0) t.grad *= e.weight;
    e.residual->addVjp(x, *t.residual, t.grad, g);
  }
}

void CostSum::addGaussNewtonHessian(const KnotPoint& x, CostData& d, Eigen::Ref<MatrixX> H) const {
  for (size_t k = 0; k < terms_.size(); ++k) {
    const Entry& e = terms_[k];
    CostData::Term& t = d.terms[k];
    ResidualData& r = *t.residual;
    e.residual->calc(x, r);
    e.residual->calcJacobian(x, r);
    t.hess.setZero();
    e.activation->addHessian(r.r, e.weight, t.hess);
    t.JtH.noalias() = r.J.transpose() * t.hess;
    H.noalias() += t.JtH * r.J;
  }
}

void CostSum::check(const Model& model, int nu, int nf, bool terminal) const {
  for (const Entry& e : terms_) {
    if (terminal && e.residual->reads().controls()) {
      fail("terminal cost term '", e.name, "' (", e.residual->describe(),
           ") depends on a, u or f, which a terminal cost cannot");
    }
    e.residual->check(model, nu, nf);
  }
}

ResidualReads CostSum::reads() const {
  ResidualReads r;
  for (const Entry& e : terms_) r |= e.residual->reads();
  return r;
}

}  // namespace idmpc
