// The multiple-shooting Ipopt baseline of ipopt_multiple_shooting.hpp (docs/experiments.md,
// "Ipopt transcriptions").

#include "idmpc/baselines/ipopt_multiple_shooting.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "idmpc/error.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "ipopt_application.hpp"

namespace idmpc {

namespace {

using Mask = Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>;

// The multiple-shooting problem as an Ipopt NLP (variable and constraint layout in the
// header). Every evaluation at a new point linearises the problem there once (objective,
// gradient, equalities, their Jacobians and the Gauss-Newton Hessian, all from one
// MultipleShootingProblem::linearize); the other callbacks at that point read the cache.
// The starting point comes from the owner's iterate and multipliers; the final ones go back.
class ShootingNlp : public Ipopt::TNLP {
 public:
  ShootingNlp(MultipleShootingProblem& ms, ShootingIterate& z, LqSolution& y)
      : ms_(ms), z_(z), y_(y), N_(ms.N()), nx_(ms.nx()), nw_(ms.nw()), m_(ms.m()),
        n_(N_ * (nx_ + nw_) + nx_), rows_(nx_ + N_ * (m_ + nx_)), lq_(ms.createLqProblem()),
        work_(ms.createIterate()), cached_(VectorX::Zero(n_)) {
    // The state equation's pattern: its nonzeros at a first linearisation (1 and dtau for
    // vector-space joints, at any point and any dtau > 0).
    VectorX x0(ms.model().nq + ms.model().nv);
    x0 << neutralConfiguration(ms.model()), VectorX::Zero(ms.model().nv);
    ms_.iterateAtState(x0, work_);
    ms_.linearize(0.0, x0, 1.0, work_, lq_);
    A_mask_ = lq_.stages[0].A.array() != 0.0;
    B_mask_ = lq_.stages[0].B.array() != 0.0;
  }

  void setProblem(double t, const VectorX& x, double horizon) {
    t_ = t;
    x_ = x;
    horizon_ = horizon;
    valid_ = false;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = rows_;
    nnz_jac_g = jacobian(nullptr, nullptr, nullptr);  // counts the entries the structure lists
    nnz_h_lag = hessian(nullptr, nullptr, nullptr, 0.0);
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    std::fill(x_l, x_l + n, -ipopt_detail::kNoBound);
    std::fill(x_u, x_u + n, ipopt_detail::kNoBound);
    std::fill(g_l, g_l + m, 0.0);
    std::fill(g_u, g_u + m, 0.0);
    return true;
  }

  bool get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index, bool init_lambda, Ipopt::Number* lambda) override {
    if (init_x) pack(z_, x);
    if (init_z) {  // no bounds: their multipliers are zero
      std::fill(z_L, z_L + n_, 0.0);
      std::fill(z_U, z_U + n_, 0.0);
    }
    if (init_lambda) packMultipliers(y_, lambda);
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) override {
    if (!linearizeAt(x)) return false;
    obj_value = J_;
    return true;
  }

  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) override {
    if (!linearizeAt(x)) return false;
    for (int i = 0; i < N_; ++i) {
      Eigen::Map<VectorX>(grad_f + xcol(i), nx_) = lq_.stages[i].qx;
      Eigen::Map<VectorX>(grad_f + wcol(i), nw_) = lq_.stages[i].qw;
    }
    Eigen::Map<VectorX>(grad_f + xcol(N_), nx_) = lq_.qN;
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    if (!linearizeAt(x)) return false;
    Eigen::Map<VectorX>(g, nx_) = lq_.dx0;  // x - [q_0; v_0] for vector-space joints
    for (int i = 0; i < N_; ++i) {
      Eigen::Map<VectorX>(g + row(i), m_) = lq_.stages[i].d;
      Eigen::Map<VectorX>(g + row(i) + m_, nx_) = lq_.stages[i].b;
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* iRow,
                  Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {
      jacobian(iRow, jCol, nullptr);
      return true;
    }
    if (!linearizeAt(x) || !stateEquationsInPattern()) return false;
    jacobian(nullptr, nullptr, values);
    return true;
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    if (values == nullptr) {
      hessian(iRow, jCol, nullptr, 0.0);
      return true;
    }
    if (!linearizeAt(x)) return false;
    hessian(nullptr, nullptr, values, obj_factor);  // the constraints' curvature left out
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index m, const Ipopt::Number*, const Ipopt::Number* lambda,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    finalized_ = false;
    if (x == nullptr || lambda == nullptr || n != n_ || m != rows_) return;
    if (!Eigen::Map<const VectorX>(x, n).allFinite() || !Eigen::Map<const VectorX>(lambda, m).allFinite()) return;
    unpack(x, z_);
    unpackMultipliers(lambda, y_);
    finalized_ = true;
  }

  bool finalized() const { return finalized_; }

 private:
  int xcol(int i) const { return i * (nx_ + nw_); }
  int wcol(int i) const { return i * (nx_ + nw_) + nx_; }
  int row(int i) const { return nx_ + i * (m_ + nx_); }  // stage i's equalities, then its state equation

  void pack(const ShootingIterate& z, double* x) const {
    const int nv = ms_.model().nv;
    for (int i = 0; i <= N_; ++i) {
      Eigen::Map<VectorX>(x + xcol(i), nv) = z.q[i];
      Eigen::Map<VectorX>(x + xcol(i) + nv, nv) = z.v[i];
      if (i == N_) break;
      Eigen::Map<VectorX>(x + wcol(i), nv) = z.a[i];
      Eigen::Map<VectorX>(x + wcol(i) + nv, nw_ - nv) = z.f[i];
    }
  }

  void unpack(const double* x, ShootingIterate& z) const {
    const int nv = ms_.model().nv;
    for (int i = 0; i <= N_; ++i) {
      z.q[i] = Eigen::Map<const VectorX>(x + xcol(i), nv);
      z.v[i] = Eigen::Map<const VectorX>(x + xcol(i) + nv, nv);
      if (i == N_) break;
      z.a[i] = Eigen::Map<const VectorX>(x + wcol(i), nv);
      z.f[i] = Eigen::Map<const VectorX>(x + wcol(i) + nv, nw_ - nv);
    }
  }

  void packMultipliers(const LqSolution& y, double* lambda) const {
    Eigen::Map<VectorX>(lambda, nx_) = y.lambda[0];
    for (int i = 0; i < N_; ++i) {
      Eigen::Map<VectorX>(lambda + row(i), m_) = y.mu[i];
      Eigen::Map<VectorX>(lambda + row(i) + m_, nx_) = y.lambda[i + 1];
    }
  }

  void unpackMultipliers(const double* lambda, LqSolution& y) const {
    y.lambda[0] = Eigen::Map<const VectorX>(lambda, nx_);
    for (int i = 0; i < N_; ++i) {
      y.mu[i] = Eigen::Map<const VectorX>(lambda + row(i), m_);
      y.lambda[i + 1] = Eigen::Map<const VectorX>(lambda + row(i) + m_, nx_);
    }
  }

  // The linearisation at x, once per point; false if it throws or is not finite.
  bool linearizeAt(const double* x) {
    const Eigen::Map<const VectorX> xv(x, n_);
    if (valid_ && xv == cached_) return true;
    valid_ = false;
    if (!xv.allFinite()) return false;
    cached_ = xv;
    unpack(x, work_);
    try {
      J_ = ms_.linearize(t_, x_, horizon_, work_, lq_);
    } catch (...) {
      return false;
    }
    valid_ = std::isfinite(J_) && finiteBlocks();
    return valid_;
  }

  bool finiteBlocks() const {
    for (const LqStage& s : lq_.stages) {
      if (!s.qx.allFinite() || !s.qw.allFinite() || !s.b.allFinite() || !s.d.allFinite() ||
          !s.Dx.allFinite() || !s.Dw.allFinite() || !s.Qxx.allFinite() || !s.Qxw.allFinite() ||
          !s.Qww.allFinite()) {
        return false;
      }
    }
    return lq_.qN.allFinite() && lq_.QN.allFinite();
  }

  // No entry of A or B outside the pattern declared once (see the constructor).
  bool stateEquationsInPattern() const {
    for (const LqStage& s : lq_.stages) {
      if ((s.A.array() != 0.0 && !A_mask_).any() || (s.B.array() != 0.0 && !B_mask_).any()) return false;
    }
    return true;
  }

  // The Jacobian's structure (iRow, jCol) or values, in one order: -I of the initial state;
  // per stage Dx, Dw (dense), A, B (their pattern) and -I of the next state. Returns the
  // number of entries (all pointers null: only counts them).
  int jacobian(Ipopt::Index* iRow, Ipopt::Index* jCol, double* values) const {
    int k = 0;
    auto emit = [&](int r, int c, double v) {
      if (values) values[k] = v;
      if (iRow) iRow[k] = r, jCol[k] = c;
      ++k;
    };
    for (int j = 0; j < nx_; ++j) emit(j, xcol(0) + j, -1.0);
    for (int i = 0; i < N_; ++i) {
      const LqStage& s = lq_.stages[i];
      for (int r = 0; r < m_; ++r) {
        for (int c = 0; c < nx_; ++c) emit(row(i) + r, xcol(i) + c, s.Dx(r, c));
        for (int c = 0; c < nw_; ++c) emit(row(i) + r, wcol(i) + c, s.Dw(r, c));
      }
      const int r1 = row(i) + m_;
      for (int c = 0; c < nx_; ++c) {
        for (int r = 0; r < nx_; ++r) if (A_mask_(r, c)) emit(r1 + r, xcol(i) + c, s.A(r, c));
      }
      for (int c = 0; c < nw_; ++c) {
        for (int r = 0; r < nx_; ++r) if (B_mask_(r, c)) emit(r1 + r, wcol(i) + c, s.B(r, c));
      }
      for (int j = 0; j < nx_; ++j) emit(r1 + j, xcol(i + 1) + j, -1.0);
    }
    return k;
  }

  // The lower triangle of the block-diagonal Gauss-Newton Hessian, structure or values times
  // obj_factor: per stage [Qxx Qxw; Qxw^T Qww] over [x_i; w_i], then Q_N over x_N. Returns
  // the number of entries (as jacobian()).
  int hessian(Ipopt::Index* iRow, Ipopt::Index* jCol, double* values, double obj_factor) const {
    int k = 0;
    auto emit = [&](int r, int c, double v) {
      if (values) values[k] = obj_factor * v;
      if (iRow) iRow[k] = r, jCol[k] = c;
      ++k;
    };
    const int nb = nx_ + nw_;
    for (int i = 0; i < N_; ++i) {
      const LqStage& s = lq_.stages[i];
      for (int r = 0; r < nb; ++r) {
        for (int c = 0; c <= r; ++c) {
          const double h = r < nx_ ? s.Qxx(r, c) : c < nx_ ? s.Qxw(c, r - nx_) : s.Qww(r - nx_, c - nx_);
          emit(xcol(i) + r, xcol(i) + c, h);
        }
      }
    }
    for (int r = 0; r < nx_; ++r) {
      for (int c = 0; c <= r; ++c) emit(xcol(N_) + r, xcol(N_) + c, lq_.QN(r, c));
    }
    return k;
  }

  MultipleShootingProblem& ms_;
  ShootingIterate& z_;
  LqSolution& y_;
  const int N_, nx_, nw_, m_, n_, rows_;
  LqProblem lq_;
  ShootingIterate work_;
  VectorX cached_, x_;
  Mask A_mask_, B_mask_;
  double t_ = 0.0, horizon_ = 1.0, J_ = 0.0;
  bool valid_ = false, finalized_ = false;
};

InverseDynamicsOcp& vectorSpaceOcp(InverseDynamicsOcp& ocp) {
  const Model& model = ocp.model();
  if (model.nq != model.nv) {
    fail("IpoptMultipleShooting: the model's configuration is not a vector space (nq = ", model.nq,
         ", nv = ", model.nv, ": a free-flyer or another Lie-group joint); this baseline needs nq == nv");
  }
  return ocp;
}

}  // namespace

struct IpoptMultipleShooting::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<ShootingNlp> nlp;
};

IpoptMultipleShooting::IpoptMultipleShooting(InverseDynamicsOcp& ocp, IpoptMultipleShootingSettings settings)
    : ocp_(vectorSpaceOcp(ocp)), problem_(ocp), settings_(std::move(settings)), z_(problem_.createIterate()),
      shifted_(z_), y_(problem_.N(), problem_.nx(), problem_.nw(), problem_.m()), shifted_y_(y_),
      tau_(VectorX::Zero(ocp.model().nv)), impl_(std::make_unique<Impl>()) {
  const bool exact = settings_.hessian == IpoptHessian::GaussNewton;
  impl_->app = ipopt_detail::makeApplication(settings_, "IpoptMultipleShooting", exact ? "exact" : "limited-memory");
  if (settings_.warm_start_multipliers &&
      !impl_->app->Options()->SetStringValue("warm_start_init_point", "yes")) {
    fail("IpoptMultipleShooting: Ipopt rejected option warm_start_init_point = yes");
  }
  impl_->nlp = new ShootingNlp(problem_, z_, y_);
}

IpoptMultipleShooting::~IpoptMultipleShooting() = default;

// The previous solution (knot times t_ + i horizon_ / N) at the knot times t + i horizon / N.
void IpoptMultipleShooting::shift(double t, double horizon) {
  problem_.shift(z_, y_, t_, horizon_, t, horizon, shifted_, shifted_y_);
  std::swap(z_, shifted_);
  std::swap(y_, shifted_y_);
}

void IpoptMultipleShooting::startingPoint(double t, const VectorX& x, double horizon) {
  if (solved_ && settings_.warm_start) {
    shift(t, horizon);
    return;
  }
  problem_.iterateAtState(x, z_);
  for (VectorX& l : y_.lambda) l.setZero();
  for (VectorX& m : y_.mu) m.setZero();
}

double IpoptMultipleShooting::residualNormAt(double t, const VectorX& x, double horizon) {
  try {
    problem_.toU(z_, y_, horizon, U_);
    ocp_.residual(t, x, horizon, U_, F_);
    return F_.allFinite() ? F_.norm() : std::numeric_limits<double>::infinity();
  } catch (...) {
    return std::numeric_limits<double>::infinity();
  }
}

IpoptMultipleShootingResult IpoptMultipleShooting::solve(double t, const VectorX& x, double horizon) {
  if (!std::isfinite(t)) fail("IpoptMultipleShooting: time t is not finite (", t, ")");
  if (!(horizon > 0.0) || !std::isfinite(horizon)) {
    fail("IpoptMultipleShooting: horizon must be positive and finite, got ", horizon);
  }
  checkVector(x, problem_.model().nq + problem_.model().nv, "IpoptMultipleShooting: state x = [q; v]");
  startingPoint(t, x, horizon);
  t_ = t;
  horizon_ = horizon;
  solved_ = true;
  IpoptMultipleShootingResult r;
  r.start_residual_norm = residualNormAt(t, x, horizon);
  const ShootingIterate z_start = z_;
  const LqSolution y_start = y_;
  auto restore = [&] {
    z_ = z_start;
    y_ = y_start;
  };
  impl_->nlp->setProblem(t, x, horizon);
  const auto start = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus rc = ipopt_detail::optimize(*impl_->app, impl_->nlp);
  r.iterations = ipopt_detail::iterationCount(*impl_->app);
  if (ipopt_detail::converged(rc) && r.iterations == 0 && settings_.max_iter > 0) {
    r.iterations += ipopt_detail::oneMoreIteration(*impl_->app, impl_->nlp, settings_, restore);
  }
  const auto stop = std::chrono::steady_clock::now();
  r.wall_ms = std::chrono::duration<double, std::milli>(stop - start).count();
  r.status = ipopt_detail::statusOf(rc);
  if (r.status == IpoptNmpcStatus::Failed || !impl_->nlp->finalized()) restore();
  try {
    const MultipleShootingProblem::Evaluation e = problem_.evaluate(t, x, horizon, z_);
    r.objective = e.cost;
    r.violation = e.violation;
  } catch (...) {
    r.objective = r.violation = std::numeric_limits<double>::quiet_NaN();
    r.status = IpoptNmpcStatus::Failed;
  }
  return r;
}

const VectorX& IpoptMultipleShooting::torque(const VectorX& q, const VectorX& v) {
  tau_ = problem_.torque(q, v, z_);
  for (int k : problem_.model().passive_dofs) tau_[k] = 0.0;
  return tau_;
}

}  // namespace idmpc
