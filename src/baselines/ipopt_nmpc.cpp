#include "idmpc/baselines/ipopt_nmpc.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "idmpc/error.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "ipopt_application.hpp"

namespace idmpc {

namespace {

using ipopt_detail::kNoBound;

bool allFinite(const double* p, int n) {
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(p[k])) return false;
  }
  return true;
}

// The horizon problem as an Ipopt NLP: n = dimU free variables, no constraints. It reads and
// writes the owner's solution vector: the starting point comes from it and the final iterate
// goes back into it.
class HorizonNlp : public Ipopt::TNLP {
 public:
  HorizonNlp(ForwardDynamicsOcp& ocp, VectorX& U)
      : ocp_(ocp), U_(U), n_(ocp.dimU()), work_(VectorX::Zero(n_)), grad_x_(VectorX::Zero(n_)),
        grad_(VectorX::Zero(n_)), F_(VectorX::Zero(n_)) {}

  void setProblem(double t, const VectorX& x, double horizon) {
    t_ = t;
    x_ = x;
    horizon_ = horizon;
    grad_valid_ = false;
    finalized_ = false;
  }

  bool finalized() const { return finalized_; }
  /// Forgets the final iterate Ipopt reported (when the owner keeps another point).
  void discardFinal() { finalized_ = false; }
  double finalObjective() const { return final_objective_; }

  /// ||dJ/dU||_inf at U_ (reusing Ipopt's last gradient evaluation when it was at U_).
  double gradientNormAtSolution() {
    if (!(grad_valid_ && grad_x_ == U_)) {
      if (!gradient(U_.data())) return std::numeric_limits<double>::infinity();
    }
    return grad_.lpNorm<Eigen::Infinity>();
  }

  double objectiveAt(const VectorX& U) { return ocp_.augmentedCost(t_, x_, horizon_, U); }

  /// ||F||_2 at U (infinite when it cannot be evaluated).
  double residualNormAt(const VectorX& U) {
    return gradient(U.data()) ? F_.norm() : std::numeric_limits<double>::infinity();
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = n_;
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = 0;  // the Hessian is approximated (limited-memory BFGS)
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                       Ipopt::Number*, Ipopt::Number*) override {
    for (Ipopt::Index k = 0; k < n; ++k) {
      x_l[k] = -kNoBound;
      x_u[k] = kNoBound;
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool init_lambda,
                          Ipopt::Number*) override {
    // There are no bounds and no constraints, hence no multipliers to initialise.
    if (!init_x || init_z || init_lambda) return false;
    Eigen::Map<VectorX>(x, n) = U_;
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) override {
    try {
      work_ = Eigen::Map<const VectorX>(x, n);
      obj_value = ocp_.augmentedCost(t_, x_, horizon_, work_);
    } catch (...) {
      return false;
    }
    // A non-finite cost (a diverging rollout) makes Ipopt shorten the step.
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool,
                   Ipopt::Number* grad_f) override {
    if (!gradient(x)) return false;
    Eigen::Map<VectorX>(grad_f, n) = grad_;
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Number*) override {
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index*, Ipopt::Index*, Ipopt::Number*) override {
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (x == nullptr || n != n_ || !allFinite(x, n)) return;  // keep the initial guess
    U_ = Eigen::Map<const VectorX>(x, n);
    final_objective_ = obj_value;
    finalized_ = true;
  }

 private:
  // grad_ = dtau F(x), remembered together with x.
  bool gradient(const double* x) {
    grad_valid_ = false;
    try {
      grad_x_ = Eigen::Map<const VectorX>(x, n_);
      ocp_.residual(t_, x_, horizon_, grad_x_, F_);
    } catch (...) {
      return false;
    }
    grad_ = (horizon_ / ocp_.N()) * F_;
    if (!allFinite(grad_.data(), n_)) return false;
    grad_valid_ = true;
    return true;
  }

  ForwardDynamicsOcp& ocp_;
  VectorX& U_;
  const int n_;
  double t_ = 0.0, horizon_ = 0.0;
  VectorX x_, work_, grad_x_, grad_, F_;
  bool grad_valid_ = false, finalized_ = false;
  double final_objective_ = 0.0;
};

}  // namespace

struct IpoptNmpc::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<HorizonNlp> nlp;
};

IpoptNmpc::IpoptNmpc(ForwardDynamicsOcp& ocp, IpoptNmpcSettings settings)
    : ocp_(ocp), settings_(std::move(settings)), U_(VectorX::Zero(ocp.dimU())),
      impl_(std::make_unique<Impl>()) {
  if (ocp_.stageSize() != ocp_.nu()) {
    fail("IpoptNmpc: the ocp has ", ocp_.stageSize() - ocp_.nu(),
         " user-constraint rows per stage; this baseline supports unconstrained problems only");
  }
  impl_->app = ipopt_detail::makeApplication(settings_, "IpoptNmpc", "limited-memory");
  // No watchdog: on this problem it accepts unchecked steps whose rollouts diverge (costs of
  // 1e58 with finite values), which spoils the quasi-Newton memory and ends in a failed
  // restoration phase; with the plain filter line search such steps are backtracked.
  if (!impl_->app->Options()->SetIntegerValue("watchdog_shortened_iter_trigger", 0)) {
    fail("IpoptNmpc: Ipopt rejected option watchdog_shortened_iter_trigger = 0");
  }
  impl_->nlp = new HorizonNlp(ocp_, U_);
}

IpoptNmpc::~IpoptNmpc() = default;

void IpoptNmpc::setSolution(const VectorX& U) {
  checkVector(U, ocp_.dimU(), "IpoptNmpc: solution U");
  U_ = U;
}

const VectorX& IpoptNmpc::torque() { return ocp_.torque(U_); }

// The solve that met tol at its starting point is followed by one of a single iteration from
// the same point (see ipopt_nmpc.hpp). Its tol is out of reach, so it ends at max_iter = 1;
// if it fails instead, the starting point is kept. Returns the iterations it made.
int IpoptNmpc::oneMoreIteration() {
  const VectorX U_start = U_;
  return ipopt_detail::oneMoreIteration(*impl_->app, impl_->nlp, settings_, [&] {
    U_ = U_start;
    impl_->nlp->discardFinal();
  });
}

IpoptNmpcResult IpoptNmpc::solve(double t, const VectorX& x, double horizon) {
  if (!std::isfinite(t)) fail("IpoptNmpc: time t is not finite (", t, ")");
  if (!(horizon > 0.0) || !std::isfinite(horizon)) {
    fail("IpoptNmpc: horizon must be positive and finite, got ", horizon);
  }
  checkVector(x, ocp_.dimX(), "IpoptNmpc: state x = [q; v]");
  if (!settings_.warm_start) U_.setZero();

  HorizonNlp& nlp = *impl_->nlp;
  nlp.setProblem(t, x, horizon);
  IpoptNmpcResult result;
  result.start_residual_norm = nlp.residualNormAt(U_);
  const auto start = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus rc = ipopt_detail::optimize(*impl_->app, impl_->nlp);
  result.iterations = ipopt_detail::iterationCount(*impl_->app);
  if (ipopt_detail::converged(rc) && result.iterations == 0 && settings_.max_iter > 0) {
    result.iterations += oneMoreIteration();
  }
  const auto stop = std::chrono::steady_clock::now();

  result.status = ipopt_detail::statusOf(rc);
  try {
    result.objective = nlp.finalized() ? nlp.finalObjective() : nlp.objectiveAt(U_);
    result.gradient_norm = nlp.gradientNormAtSolution();
  } catch (...) {
    result.objective = result.gradient_norm = std::numeric_limits<double>::quiet_NaN();
    result.status = IpoptNmpcStatus::Failed;
  }
  result.wall_ms = std::chrono::duration<double, std::milli>(stop - start).count();
  return result;
}

}  // namespace idmpc
