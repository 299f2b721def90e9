// What both multiple-shooting problems share (docs/newton.md): the iterate, the retraction,
// the shift, the configuration rows of the state equation, the terminal knot and the initial
// condition.

#include "idmpc/ocp/shooting_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "idmpc/error.hpp"
#include "idmpc/rbd/configuration.hpp"

namespace idmpc {

namespace {

// out = a + theta (b - a) for vectors of one size.
void lerp(const VectorX& a, const VectorX& b, double theta, VectorX& out) { out = a + theta * (b - a); }

// Position p on a grid of n + 1 points (clamped): the interval j (0 .. n - 1) and theta in
// [0, 1] with p = j + theta. For n = 0: j = 0, theta = 0.
void locate(double p, int n, int& j, double& theta) {
  if (n == 0) {
    j = 0;
    theta = 0.0;
    return;
  }
  p = std::clamp(p, 0.0, static_cast<double>(n));
  j = std::min(static_cast<int>(std::floor(p)), n - 1);
  theta = p - j;
}

}  // namespace

ShootingProblem::StateScratch::StateScratch(const Model& model)
    : Dq1(MatrixX::Zero(model.nv, model.nv)),
      Jq(Dq1),
      Jv(Dq1),
      Fq(Dq1),
      Fv(Dq1),
      phi(VectorX::Zero(model.nq)),
      step(VectorX::Zero(model.nv)),
      cq(step) {}

ShootingProblem::ShootingProblem(const Model& model, const TerminalStage& terminal, int N, int na, int nf,
                                 int nu, int m, int ni, int threads)
    : model_(model),
      terminal_(terminal),
      N_(N),
      nv_(model.nv),
      na_(na),
      nf_(nf),
      nu_(nu),
      m_(m),
      ni_(ni),
      affine_(static_cast<size_t>(std::max(ni, 0)), 0),
      terminal_data_(terminal.createData()),
      terminal_ws_(terminal.createWorkspace()) {
  // At most the cores and the stages (docs/layers.md, "Threads"); a count below 1 is the
  // formulation's to refuse.
  threads = teamSize(std::max(threads, 1), N_);
  if (threads > 1) pool_ = std::make_unique<ParallelFor>(threads);
  scratch_.assign(static_cast<size_t>(threads), StateScratch(model_));
  terminal_Hz_ = MatrixX::Zero(3 * nv_, 3 * nv_);
  phi_ = VectorX::Zero(model_.nq);
  step_ = VectorX::Zero(nv_);
  dq_ = step_;
}

ShootingProblem::~ShootingProblem() = default;

ShootingIterate ShootingProblem::createIterate() const {
  ShootingIterate z;
  const size_t n = static_cast<size_t>(N_);
  z.q.assign(n + 1, neutralConfiguration(model_));
  z.v.assign(n + 1, VectorX::Zero(nv_));
  z.a.assign(n, VectorX::Zero(na_));
  z.f.assign(n, VectorX::Zero(nf_));
  z.u.assign(n, VectorX::Zero(nu_));
  z.slack.assign(n, VectorX::Zero(ni_));
  z.dual.assign(n, VectorX::Zero(ni_));
  return z;
}

void ShootingProblem::setBarrier(double barrier) {
  if (!(barrier > 0.0) || !std::isfinite(barrier)) {
    fail("ShootingProblem::setBarrier: the barrier parameter must be positive and finite, got ", barrier);
  }
  barrier_ = barrier;
}

InteriorPointTerms ShootingProblem::interiorPoint(int i, const ShootingIterate& z) const {
  if (ni_ == 0) return {};
  const size_t k = static_cast<size_t>(i);
  return {&z.slack[k], &z.dual[k], barrier_};
}

void ShootingProblem::addInequalities(int i, double dtau, const VectorX& g, const ShootingIterate& z,
                                      Evaluation& e) const {
  if (ni_ == 0) return;
  const VectorX& s = z.slack[static_cast<size_t>(i)];
  e.violation += dtau * (g - s).lpNorm<1>();
  double logs = 0.0;
  for (int r = 0; r < ni_; ++r) {
    if (!(s[r] > 0.0)) {
      e.barrier = std::numeric_limits<double>::infinity();
      return;
    }
    logs += std::log(s[r]);
  }
  e.barrier -= dtau * barrier_ * logs;
}

void ShootingProblem::initializeInequalities(double t, const VectorX& x, double horizon, ShootingIterate& z,
                                             bool only_invalid) {
  if (ni_ == 0) return;
  checkIterate(z);
  auto valid = [](double s) { return s > 0.0 && std::isfinite(s); };
  bool any = !only_invalid;
  for (size_t i = 0; i < z.slack.size() && !any; ++i) {
    for (int r = 0; r < ni_; ++r) any = any || !valid(z.slack[i][r]) || !valid(z.dual[i][r]);
  }
  if (!any) return;
  evaluate(t, x, horizon, z);
  const double floor = std::sqrt(barrier_);
  for (int i = 0; i < N_; ++i) {
    const size_t k = static_cast<size_t>(i);
    const VectorX& g = inequalityValues(i);
    for (int r = 0; r < ni_; ++r) {
      if (only_invalid && valid(z.slack[k][r]) && valid(z.dual[k][r])) continue;
      z.slack[k][r] = std::isfinite(g[r]) ? std::max(g[r], floor) : floor;
      z.dual[k][r] = barrier_ / z.slack[k][r];
    }
  }
}

void ShootingProblem::checkIterate(const ShootingIterate& z) const {
  const size_t n = static_cast<size_t>(N_);
  if (z.q.size() != n + 1 || z.v.size() != n + 1 || z.a.size() != n || z.f.size() != n || z.u.size() != n) {
    fail("ShootingProblem: the iterate has ", z.q.size(), " q, ", z.v.size(), " v, ", z.a.size(), " a, ",
         z.f.size(), " f and ", z.u.size(), " u; the problem has N = ", N_, " (N + 1 states, N stages)");
  }
  for (size_t i = 0; i <= n; ++i) {
    checkVector(z.q[i], model_.nq, "ShootingProblem: q_i");
    checkVector(z.v[i], nv_, "ShootingProblem: v_i");
    if (i == n) break;
    checkVector(z.a[i], na_, "ShootingProblem: a_i");
    checkVector(z.f[i], nf_, "ShootingProblem: f_i");
    checkVector(z.u[i], nu_, "ShootingProblem: u_i");
  }
  if (z.slack.size() != n || z.dual.size() != n) {
    fail("ShootingProblem: the iterate has ", z.slack.size(), " slack and ", z.dual.size(),
         " dual vectors; the problem has N = ", N_, " stages");
  }
  for (size_t i = 0; i < n; ++i) {
    // Values are the interior point's business (initializeInequalities); sizes only here.
    if (z.slack[i].size() != ni_ || z.dual[i].size() != ni_) {
      fail("ShootingProblem: stage ", i, "'s slacks and duals have ", z.slack[i].size(), " and ",
           z.dual[i].size(), " entries; the stage has ", ni_, " inequality rows");
    }
  }
}

bool ShootingProblem::allFinite(const ShootingIterate& z) {
  for (const auto* list : {&z.q, &z.v, &z.a, &z.f, &z.u, &z.slack, &z.dual}) {
    for (const VectorX& x : *list) {
      if (!x.allFinite()) return false;
    }
  }
  return true;
}

void ShootingProblem::iterateAtState(const VectorX& x, ShootingIterate& z) const {
  checkVector(x, model_.nq + nv_, "ShootingProblem::iterateAtState: x");
  z = createIterate();
  for (VectorX& q : z.q) q = x.head(model_.nq);
  for (VectorX& v : z.v) v = x.tail(nv_);
}

void ShootingProblem::retract(const ShootingIterate& z, const LqSolution& step, double alpha,
                              ShootingIterate& out) {
  if (&out != &z) out = z;
  for (size_t i = 0; i <= static_cast<size_t>(N_); ++i) {
    const VectorX& dx = step.dx[i];
    step_ = alpha * dx.head(nv_);
    integrate(model_, z.q[i], step_, phi_);  // z.q[i] may be out.q[i]
    out.q[i] = phi_;
    out.v[i] = z.v[i] + alpha * dx.tail(nv_);
    if (i == static_cast<size_t>(N_)) break;
    const VectorX& dw = step.dw[i];
    out.a[i] = z.a[i] + alpha * dw.head(na_);
    out.f[i] = z.f[i] + alpha * dw.segment(na_, nf_);
    out.u[i] = z.u[i] + alpha * dw.tail(nu_);
  }
}

void ShootingProblem::shift(const ShootingIterate& z, const LqSolution& y, double t_old, double horizon_old,
                            double t, double horizon, ShootingIterate& out, LqSolution& y_out) {
  const double dtau_old = horizon_old / N_, dtau = horizon / N_;
  int j = 0;
  double theta = 0.0;
  for (int i = 0; i <= N_; ++i) {
    locate((t + i * dtau - t_old) / dtau_old, N_, j, theta);
    difference(model_, z.q[j], z.q[j + 1], dq_);
    step_ = theta * dq_;
    integrate(model_, z.q[j], step_, out.q[i]);
    lerp(z.v[j], z.v[j + 1], theta, out.v[i]);
    lerp(y.lambda[j], y.lambda[j + 1], theta, y_out.lambda[i]);
  }
  for (int i = 0; i < N_; ++i) {
    locate((t + i * dtau - t_old) / dtau_old, N_ - 1, j, theta);
    const int k = std::min(j + 1, N_ - 1);
    lerp(z.a[j], z.a[k], theta, out.a[i]);
    lerp(z.f[j], z.f[k], theta, out.f[i]);
    lerp(z.u[j], z.u[k], theta, out.u[i]);
    lerp(y.mu[j], y.mu[k], theta, y_out.mu[i]);
    y_out.mu[i] *= dtau / dtau_old;
    // Slacks and duals per unit of time (docs/inequalities.md): interpolated as they are;
    // convex combinations of positive entries stay positive.
    lerp(z.slack[j], z.slack[k], theta, out.slack[i]);
    lerp(z.dual[j], z.dual[k], theta, out.dual[i]);
  }
}

// q_{i+1} = q_i (+) dtau v_i in the explicit form of docs/newton.md ("State equation"): the
// increment dq_{i+1} (q_{i+1} (+) dq_{i+1} the new knot) equals
//   F(dq_i, dv_i) = phi(q_i (+) dq_i, v_i + dv_i) (-) q_{i+1},   phi(q, v) = q (+) dtau v,
// linearised: dq_{i+1} = c_q + Dq1 (Jq dq_i + dtau Jv dv_i), c_q = F(0), Dq1 the Jacobian of
// the difference in its second argument.
void ShootingProblem::stateEquationJacobians(const VectorX& q, const VectorX& v, const VectorX& q_next,
                                             double dtau, StateScratch& w) const {
  if (model_.nq == model_.nv) {  // vector-space joints: F is linear, Fq = I, Fv = dtau I
    w.cq = q + dtau * v - q_next;
    w.Fq.setIdentity();
    w.Fv.setZero();
    w.Fv.diagonal().setConstant(dtau);
    return;
  }
  w.step = dtau * v;
  integrate(model_, q, w.step, w.phi);
  difference(model_, q_next, w.phi, w.cq);
  dDifferenceDq1(model_, q_next, w.phi, w.Dq1);
  dIntegrateDq(model_, q, w.step, w.Jq);
  dIntegrateDv(model_, q, w.step, w.Jv);
  w.Fq.noalias() = w.Dq1 * w.Jq;
  w.Fv.noalias() = dtau * w.Dq1 * w.Jv;
}

void ShootingProblem::linearizeConfigurationRows(int i, double dtau, const ShootingIterate& z, LqStage& s,
                                                 StateScratch& w) const {
  const size_t k = static_cast<size_t>(i);
  stateEquationJacobians(z.q[k], z.v[k], z.q[k + 1], dtau, w);
  s.A.topLeftCorner(nv_, nv_) = w.Fq;
  s.A.topRightCorner(nv_, nv_) = w.Fv;
  s.B.topRows(nv_).setZero();
  s.b.head(nv_) = w.cq;
}

void ShootingProblem::loadCostAndEqualities(const StageLinearization& l, double dtau, LqStage& s) const {
  const int nx = 2 * nv_, nw = na_ + nf_ + nu_;
  s.Qxx = dtau * l.H.topLeftCorner(nx, nx);
  s.Qxw = dtau * l.H.topRightCorner(nx, nw);
  s.Qww = dtau * l.H.bottomRightCorner(nw, nw);
  s.qx = dtau * l.g.head(nx);
  s.qw = dtau * l.g.tail(nw);
  s.Dx = l.Jc.leftCols(nx);
  s.Dw = l.Jc.rightCols(nw);
  s.d = l.c;
}

double ShootingProblem::configurationViolation(int i, double dtau, const ShootingIterate& z) {
  const size_t k = static_cast<size_t>(i);
  StateScratch& w = scratch_[0];
  w.step = dtau * z.v[k];
  integrate(model_, z.q[k], w.step, w.phi);
  difference(model_, z.q[k + 1], w.phi, w.cq);
  return w.cq.lpNorm<1>();
}

void ShootingProblem::checkLinearizeInputs(const VectorX& x, double horizon, const LqProblem& lq,
                                           const char* where) const {
  checkVector(x, model_.nq + nv_, where);
  if (!(horizon > 0.0) || !std::isfinite(horizon)) {
    fail(where, ": the horizon must be positive and finite, got ", horizon);
  }
  if (lq.N() != N_) fail(where, ": the LqProblem has N = ", lq.N(), ", not ", N_);
}

double ShootingProblem::linearizeTerminalAndInitial(double t, const VectorX& x, double horizon,
                                                    const ShootingIterate& z, LqProblem& lq) {
  const size_t n = static_cast<size_t>(N_);
  const double J = terminal_.linearize(t + horizon, horizon, z.q[n], z.v[n], terminal_ws_, terminal_data_,
                                       terminal_Hz_, lq.QN);
  lq.qN << terminal_data_.g.q, terminal_data_.g.v;
  difference(model_, z.q[0], x.head(model_.nq), dq_);
  lq.dx0 << dq_, x.tail(nv_) - z.v[0];
  return J;
}

void ShootingProblem::evaluateTerminalAndInitial(double t, const VectorX& x, double horizon,
                                                 const ShootingIterate& z, Evaluation& e) {
  const size_t n = static_cast<size_t>(N_);
  e.cost += terminal_.value(t + horizon, horizon, z.q[n], z.v[n], terminal_ws_, terminal_data_);
  difference(model_, z.q[0], x.head(model_.nq), dq_);
  e.violation += dq_.lpNorm<1>() + (x.tail(nv_) - z.v[0]).lpNorm<1>();
}

}  // namespace idmpc
