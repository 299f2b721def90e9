#pragma once

// What the Newton-type solver needs of a multiple-shooting problem (docs/newton.md), whatever
// its formulation: per knot the state (q_i, v_i) as a variable with the state equation
//   q_{i+1} = q_i (+) dtau v_i,   v_{i+1} = v_i + dtau a_i,
// per stage its own variables w_i, the stage's equalities, and an objective
// phi(q_N, v_N) + sum_i dtau L_i. The inverse-dynamics problem (MultipleShootingProblem) has
// w_i = [a_i, f_i] and u_i = ID(...) condensed out; the forward-dynamics one
// (ForwardDynamicsShootingProblem) has w_i = u_i and a_i = FD(q_i, v_i, S^T u_i) condensed
// out. This base holds what both share: the iterate's sizes and checks, the retraction of a
// step, the shift of a solution to new knot times, the configuration rows of the state
// equation, the terminal cost and the initial condition.

#include <memory>
#include <vector>

#include "idmpc/ocp/lq_problem.hpp"
#include "idmpc/ocp/stage.hpp"
#include "idmpc/rbd/model.hpp"
#include "idmpc/util/parallel_for.hpp"

namespace idmpc {

/// The Hessian of a stage in the linearisation (docs/newton.md, "Hessians").
///  - GaussNewton: the costs' Gauss-Newton Hessians with the dependent variable (u in the
///    ID formulation, a in the FD one) condensed; the second derivatives of the dynamics, of
///    the contacts and of the constraints are left out. No multipliers needed; linear
///    convergence.
///  - LagrangianDifferences: the Hessian of the stage's Lagrangian (cost and multiplier-
///    weighted equalities, u condensed) by central differences of its analytical gradient
///    (the C/GMRES stage gradient, 2 (3 nv + nf) evaluations per stage), the terminal cost's
///    and the free-flyer state equation's likewise: exact to O(eps^2), and Newton's local
///    rate. Offline solves; not for real time. The ID formulation only.
enum class HessianMode { GaussNewton, LagrangianDifferences };

/// The primal variables of a multiple-shooting problem. The stage variables w_i are
/// [a_i, f_i] in the inverse-dynamics formulation (u empty) and [u_i] in the forward one
/// (a and f empty): every stage list has N entries, the empty ones of size 0. With
/// inequality terms, each stage also has the interior point's slacks s_i > 0 and duals
/// lambda_i > 0 (docs/inequalities.md, "Interior point"), one per inequality row; zero
/// entries mean "not yet initialised" (ShootingProblem::initializeInequalities).
struct ShootingIterate {
  std::vector<VectorX> q, v;     // N + 1 each
  std::vector<VectorX> a, f, u;  // N each; f: all declared contacts' slots
  std::vector<VectorX> slack, dual;  // N each, ni() entries
};

class ShootingProblem {
 public:
  struct Evaluation {
    double cost = 0.0;       // the objective
    /// The l1 norm of all equalities: x_0, state equations, stages', and the inequalities'
    /// sum_i dtau |g_i - s_i|_1.
    double violation = 0.0;
    /// The barrier term -barrier() sum_i dtau sum_r log s_ir (+inf for a slack <= 0).
    double barrier = 0.0;
  };

  virtual ~ShootingProblem();
  ShootingProblem(const ShootingProblem&) = delete;
  ShootingProblem& operator=(const ShootingProblem&) = delete;

  int N() const { return N_; }
  /// The threads of the stage loop: the requested count after teamSize (at most the cores and
  /// N; docs/layers.md, "Threads").
  int threads() const { return pool_ ? pool_->threads() : 1; }
  int nx() const { return 2 * nv_; }
  /// The stage variables: [da, df] (ID) or [du] (FD).
  int nw() const { return na_ + nf_ + nu_; }
  int m() const { return m_; }
  /// The inequality rows of a stage (docs/inequalities.md); 0 without inequality terms.
  int ni() const { return ni_; }
  const Model& model() const { return model_; }

  /// The barrier parameter of the interior point's problem, positive and finite (default
  /// 1e-3); idmpc::Error otherwise. The solver sets it.
  void setBarrier(double barrier);
  double barrier() const { return barrier_; }
  /// The inequalities' values g_i (ni()) of stage i at the last linearize or evaluate.
  virtual const VectorX& inequalityValues(int i) const = 0;
  /// Their Jacobian over y_i = [dx_i, dw_i] (ni() x (nx + nw)) at the last linearize.
  virtual const MatrixX& inequalityJacobian(int i) const = 0;
  /// Per inequality row (ni()), 1 where g is affine in y_i, so that a step of length alpha
  /// moves it by exactly alpha G_i dy_i (StageInequalities::affineRows); the solver keeps
  /// these rows feasible (docs/inequalities.md, "Affine rows").
  const std::vector<char>& affineInequalities() const { return affine_; }
  /// The interior point's start (docs/inequalities.md, "Initialisation"): every slack that is
  /// not positive and finite (or every slack, with only_invalid false) set to
  /// max(g_ir, sqrt(barrier)), its dual to barrier / s_ir; the same for a dual that is not
  /// positive. One evaluation of the problem at z when something is set; none otherwise.
  void initializeInequalities(double t, const VectorX& x, double horizon, ShootingIterate& z,
                              bool only_invalid = true);

  ShootingIterate createIterate() const;
  LqProblem createLqProblem() const { return LqProblem(N_, nx(), nw(), m_); }
  /// Throws idmpc::Error if z has other sizes or a non-finite entry.
  void checkIterate(const ShootingIterate& z) const;
  /// Whether every entry of z is finite (no sizes checked).
  static bool allFinite(const ShootingIterate& z);
  /// A cold start: every knot at the state x (q_i = q, v_i = v), the stage variables zero.
  void iterateAtState(const VectorX& x, ShootingIterate& z) const;

  /// The LQ subproblem of a Newton step at z (docs/newton.md, "Linearisation"), for the
  /// initial state x at time t and the horizon length `horizon`, with Gauss-Newton Hessians.
  /// Returns the objective at z.
  virtual double linearize(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                           LqProblem& lq) = 0;
  /// The same with the stage Hessians of `mode`, for LagrangianDifferences with the
  /// multipliers of `multipliers` (an LqSolution of this problem's size).
  virtual double linearize(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                           LqProblem& lq, HessianMode mode, const LqSolution& multipliers) = 0;
  virtual Evaluation evaluate(double t, const VectorX& x, double horizon, const ShootingIterate& z) = 0;
  /// The torque to apply at the measured state x (nq + nv), all nv entries, the passive ones
  /// zero: eq. (33), at the state eq. (34) predicts `delay` ahead where it depends on it.
  virtual const VectorX& appliedTorque(const VectorX& x, double delay, const ShootingIterate& z) = 0;
  /// The U of the single-shooting problem this one transcribes (InverseDynamicsOcp or
  /// ForwardDynamicsOcp), with the stage multipliers of `multipliers` divided by dtau.
  virtual void toU(const ShootingIterate& z, const LqSolution& multipliers, double horizon,
                   VectorX& U) const = 0;
  /// The iterate of a U of that single-shooting problem at the state x: its stage variables
  /// and their rollout.
  virtual void iterateFromU(const VectorX& x, double horizon, const VectorX& U, ShootingIterate& z) const = 0;

  /// After a shift to a new contact schedule (NewtonMpc::update): the variables of slots the
  /// schedule has made active where the iterate has no load on them get a start that bears
  /// load (MultipleShootingProblem: docs/walking.md, "Warm start at a landing"). None here.
  virtual void warmStartSchedule(ShootingIterate&) {}

  /// out = z (+) alpha step: q_i (+) alpha dq_i, the others added (out may be z).
  void retract(const ShootingIterate& z, const LqSolution& step, double alpha, ShootingIterate& out);
  /// The solution z (and its multipliers y) of the knot times t_old + i horizon_old / N moved
  /// to the knot times t + i horizon / N: per knot the state interpolated between the two old
  /// knots around its time (on the manifold for q), per stage its variables and multipliers
  /// likewise between the old stages (mu rescaled to the new dtau, being dtau times the
  /// stage's own multiplier), lambda as the states; beyond the old horizon the last knot or
  /// stage is held. out and y_out must be other objects than z and y, of this problem's sizes.
  void shift(const ShootingIterate& z, const LqSolution& y, double t_old, double horizon_old, double t,
             double horizon, ShootingIterate& out, LqSolution& y_out);

 protected:
  /// The model and terminal stage must outlive the problem. na, nf, nu: the stage variables'
  /// blocks (see ShootingIterate); m: the stage equalities; ni: the inequality rows; threads
  /// for the stage loop.
  ShootingProblem(const Model& model, const TerminalStage& terminal, int N, int na, int nf, int nu, int m,
                  int ni, int threads);
  /// The interior point's terms of stage i at z for the stage's linearize (none when ni = 0).
  InteriorPointTerms interiorPoint(int i, const ShootingIterate& z) const;
  /// Stage i's inequality terms of an Evaluation from its values g: dtau |g - s|_1 into
  /// e.violation, the barrier term into e.barrier.
  void addInequalities(int i, double dtau, const VectorX& g, const ShootingIterate& z, Evaluation& e) const;

  // The configuration rows of the state equation in the explicit form of docs/newton.md
  // ("State equation"), per thread.
  struct StateScratch {
    MatrixX Dq1, Jq, Jv, Fq, Fv;
    VectorX phi, step, cq;
    explicit StateScratch(const Model& model);
  };
  void stateEquationJacobians(const VectorX& q, const VectorX& v, const VectorX& q_next, double dtau,
                              StateScratch& w) const;
  /// The configuration rows of stage i's state equation: A's top rows [Fq Fv], b's top c_q.
  void linearizeConfigurationRows(int i, double dtau, const ShootingIterate& z, LqStage& s,
                                  StateScratch& w) const;
  /// The LQ stage's cost and equality blocks from a stage linearisation over [dx, dw]:
  /// dtau times H and g, the equalities as they are.
  void loadCostAndEqualities(const StageLinearization& l, double dtau, LqStage& s) const;
  /// The l1 norm of c_q of stage i (thread 0's scratch).
  double configurationViolation(int i, double dtau, const ShootingIterate& z);
  /// stage(i, thread) for i = 0 .. N - 1, on the problem's threads.
  template <typename F>
  void forEachStage(F&& stage) {
    if (pool_) {
      pool_->run(N_, stage);
    } else {
      for (int i = 0; i < N_; ++i) stage(i, 0);
    }
  }
  /// The terminal cost's value, gradient and Gauss-Newton Hessian into lq (QN, qN) and the
  /// initial condition dx0 = x (-) x_0. Returns the terminal cost.
  double linearizeTerminalAndInitial(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                                     LqProblem& lq);
  /// The terminal cost, and the l1 norm of the initial condition into e.violation.
  void evaluateTerminalAndInitial(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                                  Evaluation& e);
  /// Throws idmpc::Error for an x, horizon or LqProblem that does not fit (`where`: the caller).
  void checkLinearizeInputs(const VectorX& x, double horizon, const LqProblem& lq, const char* where) const;

  const Model& model_;
  const TerminalStage& terminal_;
  int N_, nv_, na_, nf_, nu_, m_, ni_;
  std::vector<char> affine_;  // set by the formulation's constructor; all 0 otherwise
  double barrier_ = 1e-3;
  std::vector<StateScratch> scratch_;  // per thread
  std::unique_ptr<ParallelFor> pool_;  // null for one thread
  StageData terminal_data_;
  StageWorkspace terminal_ws_;
  MatrixX terminal_Hz_;
  VectorX phi_, step_, dq_;
};

}  // namespace idmpc
