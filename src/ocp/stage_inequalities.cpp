// A stage's inequality terms (docs/inequalities.md): their rows under the contact schedule,
// and the interior point's terms of one stage, condensed over z before the stage's own
// condensing (docs/inequalities.md, "Condensing").

#include <string>

#include "idmpc/error.hpp"
#include "idmpc/ocp/stage.hpp"

namespace idmpc {

StageInequalities::StageInequalities(InequalityConstraints terms, const Model& model, int nu,
                                     const std::vector<FrameForce>& contacts, const char* who)
    : terms_(std::move(terms)) {
  const int nf = totalDim(contacts);
  for (const auto& t : terms_) {
    if (!t) fail(who, ": an inequality term is null");
    t->check(model, nu, nf);
    const int slot = t->forceSlot();
    int index = -1;
    if (slot >= 0) {
      int offset = 0;
      for (size_t k = 0; k < contacts.size(); ++k) {
        if (offset == slot) index = static_cast<int>(k);
        offset += contactDim(contacts[k].type);
      }
      if (index < 0) fail(who, ": the ", t->describe(), " reads force slot ", slot, ", which is no declared contact's");
    }
    contact_.push_back(index);
    rows_ += t->dim();
  }
  const KnotLayout layout(model.nv, nu, nf);
  support_begin_.push_back(0);
  for (const auto& t : terms_) {
    const std::vector<int> cols = t->support(layout);
    for (const int j : cols) {
      if (j < 0 || j >= layout.size()) fail(who, ": the ", t->describe(), " names column ", j, " of z, which has ", layout.size());
    }
    for (int r = 0; r < t->dim(); ++r) {
      support_.insert(support_.end(), cols.begin(), cols.end());
      support_begin_.push_back(static_cast<int>(support_.size()));
    }
  }
}

std::vector<char> StageInequalities::affineRows(int dependent, int n) const {
  std::vector<char> affine;
  affine.reserve(static_cast<size_t>(rows_));
  int r = 0;
  for (const auto& t : terms_) {
    for (int j = 0; j < t->dim(); ++j, ++r) {
      bool reads_dependent = false;
      for (const int* c = supportBegin(r); c != supportEnd(r); ++c) {
        reads_dependent = reads_dependent || (*c >= dependent && *c < dependent + n);
      }
      affine.push_back(t->affine() && !reads_dependent ? 1 : 0);
    }
  }
  return affine;
}

bool StageInequalities::dropped(const ContactSchedule* schedule, int i, size_t term) const {
  return schedule && contact_[term] >= 0 && !schedule->active(i, contact_[term]);
}

void StageInequalities::value(const ContactSchedule* schedule, int i, const KnotPoint& x,
                              Eigen::Ref<VectorX> g) const {
  int r = 0;
  for (size_t k = 0; k < terms_.size(); ++k) {
    const int n = terms_[k]->dim();
    if (dropped(schedule, i, k)) {
      g.segment(r, n).setOnes();
    } else {
      terms_[k]->value(x, g.segment(r, n));
    }
    r += n;
  }
}

void StageInequalities::jacobian(const ContactSchedule* schedule, int i, const KnotPoint& x,
                                 Eigen::Ref<MatrixX> Gz) const {
  int r = 0;
  for (size_t k = 0; k < terms_.size(); ++k) {
    const int n = terms_[k]->dim();
    if (dropped(schedule, i, k)) {
      Gz.middleRows(r, n).setZero();
    } else {
      terms_[k]->jacobian(x, Gz.middleRows(r, n));
    }
    r += n;
  }
}

namespace {

// gz's entry at column j of z = [dq, v, a, u, f].
double& entry(KnotGradient& gz, int j) {
  const int nv = static_cast<int>(gz.q.size()), nu = static_cast<int>(gz.u.size());
  if (j < nv) return gz.q[j];
  if (j < 2 * nv) return gz.v[j - nv];
  if (j < 3 * nv) return gz.a[j - 2 * nv];
  if (j < 3 * nv + nu) return gz.u[j - 3 * nv];
  return gz.f[j - 3 * nv - nu];
}

}  // namespace

// Each inequality row has a few nonzeros (a joint's coordinate, a torque, a contact's force),
// so its rank-one term costs their square, not nz^2; the rows' supports say where to look.
void StageLinearization::addBarrier(const StageInequalities& terms, const Eigen::Ref<const VectorX>& slack,
                                    const Eigen::Ref<const VectorX>& dual, double barrier, KnotGradient& gz) {
  const int ni = static_cast<int>(gi.size());
  for (int r = 0; r < ni; ++r) {
    support.clear();
    for (const int* j = terms.supportBegin(r); j != terms.supportEnd(r); ++j) {
      if (Gz(r, *j) != 0.0) support.push_back(*j);
    }
    if (support.empty()) continue;
    const double sigma = dual[r] / slack[r];
    const double coef = sigma * (gi[r] - slack[r]) - barrier / slack[r];
    for (const int a : support) {
      const double ga = Gz(r, a);
      entry(gz, a) += coef * ga;
      for (const int b : support) Hz(a, b) += sigma * ga * Gz(r, b);
    }
  }
}

void StageLinearization::condenseInequalities(int dependent) {
  const int ni = static_cast<int>(gi.size());
  if (ni == 0) return;
  const int n = static_cast<int>(Jid.rows()), nz = static_cast<int>(Gz.cols());
  Gy.leftCols(dependent) = Gz.leftCols(dependent);
  Gy.rightCols(nz - dependent - n) = Gz.rightCols(nz - dependent - n);
  for (int r = 0; r < ni; ++r) {
    for (int k = 0; k < n; ++k) {
      const double c = Gz(r, dependent + k);
      if (c != 0.0) Gy.row(r) += c * Jid.row(k);
    }
  }
}

}  // namespace idmpc
