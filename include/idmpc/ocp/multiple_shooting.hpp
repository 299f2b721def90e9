#pragma once

// The multiple-shooting form of the inverse-dynamics problem (docs/newton.md): per stage the
// state (q_i, v_i) is a variable with the state equations
//   q_{i+1} = q_i (+) dtau v_i,   v_{i+1} = v_i + dtau a_i,
// the same Euler discretisation as the rollout (31)-(32), and a_i, f_i with
// u_i = ID(q_i, v_i, a_i, f_i) - d; the passive rows (21), Baumgarte's rows (20) (or a pinned
// force for an inactive contact) and the user constraints (22) are equalities of the stage.
// The objective is phi(q_N, v_N) + sum_i dtau L_i, that of InverseDynamicsOcp, so both
// problems have the same optimum. It is built on an InverseDynamicsOcp and shares its stage
// model, terminal cost, contact schedule (read at every evaluation) and disturbance.

#include <memory>
#include <vector>

#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/ocp/lq_problem.hpp"

namespace idmpc {

/// The Hessian of a stage in the linearisation (docs/newton.md, "Hessians").
///  - GaussNewton: the costs' Gauss-Newton Hessians with u condensed; the second derivatives
///    of inverse dynamics, of the contacts and of the constraints are left out. No
///    multipliers needed; linear convergence.
///  - LagrangianDifferences: the Hessian of the stage's Lagrangian (cost and multiplier-
///    weighted equalities, u condensed) by central differences of its analytical gradient
///    (the C/GMRES stage gradient, 2 (3 nv + nf) evaluations per stage), the terminal cost's
///    and the free-flyer state equation's likewise: exact to O(eps^2), and Newton's local
///    rate. Offline solves; not for real time.
enum class HessianMode { GaussNewton, LagrangianDifferences };

/// The primal variables of the multiple-shooting problem.
struct ShootingIterate {
  std::vector<VectorX> q, v;  // N + 1 each
  std::vector<VectorX> a, f;  // N each; f: all declared contacts' slots
};

class MultipleShootingProblem {
 public:
  /// `ocp` must outlive this problem.
  explicit MultipleShootingProblem(const InverseDynamicsOcp& ocp);

  int N() const { return N_; }
  int nx() const { return 2 * nv_; }
  int nw() const { return nv_ + nf_; }
  int m() const { return m_; }
  const Model& model() const { return model_; }
  const InverseDynamicsOcp& ocp() const { return ocp_; }

  ShootingIterate createIterate() const;
  LqProblem createLqProblem() const;
  /// Throws idmpc::Error if z has other sizes or a non-finite entry.
  void checkIterate(const ShootingIterate& z) const;

  /// The InverseDynamicsOcp's U of z and the stage multipliers of `multipliers` (an
  /// LqSolution of this problem): a_i, f_i, and eta_i, nu_i, mu_i = the LQ's mu_i / dtau (the
  /// same Lagrangian, docs/newton.md). F(U) of the InverseDynamicsOcp vanishes at a solution.
  void toU(const ShootingIterate& z, const LqSolution& multipliers, double horizon, VectorX& U) const;
  /// A cold start: every knot at the state x (q_i = q, v_i = v), a_i = 0, f_i = 0.
  void iterateAtState(const VectorX& x, ShootingIterate& z) const;
  /// The iterate of a solution U of the InverseDynamicsOcp at the state x: its a_i and f_i
  /// and their rollout (31)-(32).
  void iterateFromU(const VectorX& x, double horizon, const VectorX& U, ShootingIterate& z) const;
  /// The LQ subproblem of a Newton step at z (docs/newton.md, "Linearisation"), for the
  /// initial state x at time t and the horizon length `horizon`. Returns the objective at z.
  double linearize(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                   LqProblem& lq);
  /// The same with the stage Hessians of `mode`, for LagrangianDifferences with the stage
  /// multipliers mu_i of `multipliers` (an LqSolution of this problem's size).
  double linearize(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                   LqProblem& lq, HessianMode mode, const LqSolution& multipliers);

  struct Evaluation {
    double cost = 0.0;       // the objective
    double violation = 0.0;  // the l1 norm of all equalities: x_0, state equations, stages'
  };
  Evaluation evaluate(double t, const VectorX& x, double horizon, const ShootingIterate& z);

  /// out = z (+) alpha step: q_i (+) alpha dq_i, the others added (out may be z).
  void retract(const ShootingIterate& z, const LqSolution& step, double alpha,
               ShootingIterate& out);
  /// Eq. (33) with z's a_0 and f_0 at the state (q, v): ID(q, v, a_0, f_0) - d, all nv
  /// entries (at q = q_0, v = v_0: u_0).
  const VectorX& torque(const VectorX& q, const VectorX& v, const ShootingIterate& z);

 private:
  // The state equation's linearisation scratch (one per thread).
  struct StateScratch {
    MatrixX Dq1, Jq, Jv, Fq, Fv;
    VectorX phi, step, cq;
    explicit StateScratch(const Model& model);
  };
  void stateEquationJacobians(const VectorX& q, const VectorX& v, const VectorX& q_next, double dtau,
                              StateScratch& w) const;
  void linearizeStateEquation(int i, double dtau, const ShootingIterate& z, LqStage& s,
                              StateScratch& w) const;
  void stateEquationHessian(int i, double dtau, const ShootingIterate& z, const VectorX& lambda_q,
                            LqStage& s);
  double stateEquationViolation(int i, double dtau, const ShootingIterate& z);
  void loadStage(int i, double ti, const ShootingIterate& z);
  void lagrangianHessian(int i, double ti, double dtau, const ShootingIterate& z, const VectorX& mu,
                         LqStage& s);
  void retractionGradient(const VectorX& q, VectorX& g);
  void terminalHessian(double tN, double horizon, const ShootingIterate& z, MatrixX& QN);
  void stageGradient(int i, const VectorX& q, const VectorX& v, VectorX& g);

  const InverseDynamicsOcp& ocp_;
  const Model& model_;
  const InverseDynamicsStage& stage_;
  int N_, nv_, nf_, m_;
  std::vector<StageData> data_;
  std::vector<StageWorkspace> ws_;
  std::vector<StageLinearization> lin_;
  StageData terminal_data_;
  StageWorkspace terminal_ws_;
  MatrixX terminal_Hz_;
  std::vector<StateScratch> scratch_;
  std::vector<double> stage_cost_;
  std::unique_ptr<ParallelFor> pool_;  // the ocp's thread count; null for one thread
  MatrixX Jr_;
  VectorX phi_, step_, c_, dq_;
  // LagrangianDifferences: the C/GMRES stage evaluation's data and workspace, U_i, columns.
  StageData eval_data_;
  StageWorkspace eval_ws_;
  VectorX Ui_, Uk_, gp_, gm_, qk_, vk_;
  MatrixX Hd_;
};

}  // namespace idmpc
