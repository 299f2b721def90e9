#include "idmpc/ocp/cost.hpp"

#include <cmath>

#include "idmpc/error.hpp"

namespace idmpc {

double QuadraticActivation::value(const VectorX& r, VectorX& g) const {
  W_.apply(r, g);
  return 0.5 * r.dot(g);
}

double Activation::valueAndGradient(const VectorX& r, VectorX& g) const {
  const double a = value(r, g);
  gradient(r, g);
  return a;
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

namespace {

// The blocks of z = [dq, v, a, u, f] a residual reads (its Jacobian is zero elsewhere): their
// indices (0 .. 4), offsets and sizes.
struct Blocks {
  int n = 0;
  int index[5], offset[5], size[5];
};

Blocks readBlocks(const ResidualReads& reads, const KnotLayout& L) {
  const bool read[] = {reads.q || reads.kinematics, reads.v || reads.kinematics, reads.a || reads.kinematics, reads.u, reads.f};
  const int all_offsets[] = {L.q(), L.v(), L.a(), L.u(), L.f()};
  const int all_sizes[] = {L.nv, L.nv, L.nv, L.nu, L.nf};
  Blocks b;
  for (int k = 0; k < 5; ++k) {
    if (!read[k] || all_sizes[k] == 0) continue;
    b.index[b.n] = k;
    b.offset[b.n] = all_offsets[k];
    b.size[b.n] = all_sizes[k];
    ++b.n;
  }
  return b;
}

KnotLayout layoutOf(const ResidualData& r) {
  return KnotLayout(static_cast<int>(r.g.q.size()), static_cast<int>(r.g.u.size()), static_cast<int>(r.g.f.size()));
}

// The part of a gradient on block k of z.
VectorX& gradientBlock(KnotGradient& g, int k) {
  VectorX* blocks[] = {&g.q, &g.v, &g.a, &g.u, &g.f};
  return *blocks[k];
}

// H += J^T a'' J on the blocks of z the residual reads only (t.hess: a'', scaled).
void addJtHJ(const Blocks& b, const ResidualData& r, CostData::Term& t, Eigen::Ref<MatrixX> H) {
  for (int i = 0; i < b.n; ++i) {
    t.JtH.middleRows(b.offset[i], b.size[i]).noalias() = r.J.middleCols(b.offset[i], b.size[i]).transpose() * t.hess;
  }
  for (int i = 0; i < b.n; ++i) {
    for (int j = 0; j < b.n; ++j) {
      H.block(b.offset[i], b.offset[j], b.size[i], b.size[j]).noalias() +=
          t.JtH.middleRows(b.offset[i], b.size[i]) * r.J.middleCols(b.offset[j], b.size[j]);
    }
  }
}

}  // namespace

void CostSum::addGaussNewtonHessian(const KnotPoint& x, CostData& d, Eigen::Ref<MatrixX> H) const {
  for (size_t k = 0; k < terms_.size(); ++k) {
    const Entry& e = terms_[k];
    CostData::Term& t = d.terms[k];
    ResidualData& r = *t.residual;
    e.residual->calc(x, r);
    e.residual->calcJacobian(x, r);
    t.hess.setZero();
    e.activation->addHessian(r.r, e.weight, t.hess);
    addJtHJ(readBlocks(e.residual->reads(), layoutOf(r)), r, t, H);
  }
}

double CostSum::linearize(const KnotPoint& x, CostData& d, KnotGradient& g, Eigen::Ref<MatrixX> H) const {
  double J = 0.0;
  for (size_t k = 0; k < terms_.size(); ++k) {
    const Entry& e = terms_[k];
    CostData::Term& t = d.terms[k];
    ResidualData& r = *t.residual;
    const KnotLayout L = layoutOf(r);
    const int identity = e.residual->identityBlock();
    if (identity >= 0 && gradientBlock(g, identity).size() != e.residual->dim()) {
      fail("CostSum::linearize: term '", e.name, "' (", e.residual->describe(), ") has ", e.residual->dim(),
           " entries, its block of the knot ", gradientBlock(g, identity).size());
    }
    e.residual->calc(x, r);
    J += e.weight * e.activation->valueAndGradient(r.r, t.grad);
    if (e.weight != 1.0) t.grad *= e.weight;
    if (identity >= 0) {
      const int offsets[] = {L.q(), L.v(), L.a(), L.u(), L.f()};
      const int o = offsets[identity], n = e.residual->dim();
      gradientBlock(g, identity) += t.grad;
      e.activation->addHessian(r.r, e.weight, H.block(o, o, n, n));
      continue;
    }
    e.residual->calcJacobian(x, r);
    const Blocks b = readBlocks(e.residual->reads(), L);
    for (int i = 0; i < b.n; ++i) {
      gradientBlock(g, b.index[i]).noalias() += r.J.middleCols(b.offset[i], b.size[i]).transpose() * t.grad;
    }
    t.hess.setZero();
    e.activation->addHessian(r.r, e.weight, t.hess);
    addJtHJ(b, r, t, H);
  }
  return J;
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
