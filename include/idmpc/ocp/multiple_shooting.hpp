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

#include <vector>

#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/ocp/shooting_problem.hpp"

namespace idmpc {

class MultipleShootingProblem final : public ShootingProblem {
 public:
  /// `ocp` must outlive this problem.
  explicit MultipleShootingProblem(const InverseDynamicsOcp& ocp);

  const InverseDynamicsOcp& ocp() const { return ocp_; }

  /// The InverseDynamicsOcp's U of z and the stage multipliers of `multipliers` (an
  /// LqSolution of this problem): a_i, f_i, and eta_i, nu_i, mu_i = the LQ's mu_i / dtau (the
  /// same Lagrangian, docs/newton.md). F(U) of the InverseDynamicsOcp vanishes at a solution.
  void toU(const ShootingIterate& z, const LqSolution& multipliers, double horizon,
           VectorX& U) const override;
  /// The iterate of a solution U of the InverseDynamicsOcp at the state x: its a_i and f_i
  /// and their rollout (31)-(32).
  void iterateFromU(const VectorX& x, double horizon, const VectorX& U, ShootingIterate& z) const override;
  /// The LQ subproblem of a Newton step at z (docs/newton.md, "Linearisation"), for the
  /// initial state x at time t and the horizon length `horizon`. Returns the objective at z.
  double linearize(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                   LqProblem& lq) override;
  /// The same with the stage Hessians of `mode`, for LagrangianDifferences with the stage
  /// multipliers mu_i of `multipliers` (an LqSolution of this problem's size).
  double linearize(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                   LqProblem& lq, HessianMode mode, const LqSolution& multipliers) override;
  Evaluation evaluate(double t, const VectorX& x, double horizon, const ShootingIterate& z) override;
  /// A point contact active at stage i gets a share of the weight, m g / (the stage's active
  /// contacts), along the world's z when its force in z is zero (a slot pinned inactive when
  /// z was made), when the previous call's schedule had it inactive there (a landing entering
  /// the stage: its force is a leftover of the pinning or of the touch-down stage), or when
  /// the force is outside one of its inequality rows. The slacks of its rows are then set to
  /// their values there (at least sqrt(barrier)), the duals to barrier / slack.
  /// (docs/walking.md, "Warm start at a landing".)
  /// Allocates nothing; the inequality values of inequalityValues(i) are stale until the
  /// next evaluation.
  void warmStartSchedule(ShootingIterate& z) override;
  const VectorX& inequalityValues(int i) const override { return data_.at(static_cast<size_t>(i)).ineq; }
  const MatrixX& inequalityJacobian(int i) const override { return lin_.at(static_cast<size_t>(i)).Gy; }
  /// Eq. (33) at the state of eq. (34): q (+) delay v, v + delay a_0.
  const VectorX& appliedTorque(const VectorX& x, double delay, const ShootingIterate& z) override;
  /// Eq. (33) with z's a_0 and f_0 at the state (q, v): ID(q, v, a_0, f_0) - d, all nv
  /// entries (at q = q_0, v = v_0: u_0).
  const VectorX& torque(const VectorX& q, const VectorX& v, const ShootingIterate& z);

 private:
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
  const InverseDynamicsStage& stage_;
  std::vector<StageData> data_;
  std::vector<StageWorkspace> ws_;
  std::vector<StageLinearization> lin_;
  std::vector<double> stage_cost_;
  void contactRowValues(int i, const ShootingIterate& z, StageData& d);
  std::vector<char> warm_;  // warmStartSchedule: per contact, whether its slot was started
  std::vector<char> was_active_;  // warmStartSchedule: the last call's schedule (N x contacts)
  bool have_schedule_ = false;    // whether was_active_ holds one
  MatrixX Jr_;
  VectorX c_, q_app_, v_app_, tau_;
  // LagrangianDifferences: the C/GMRES stage evaluation's data and workspace, U_i, columns.
  StageData eval_data_;
  StageWorkspace eval_ws_;
  VectorX Ui_, Uk_, gp_, gm_, qk_, vk_;
  MatrixX Hd_;
};

}  // namespace idmpc
