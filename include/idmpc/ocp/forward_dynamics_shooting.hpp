#pragma once

// The multiple-shooting form of the forward-dynamics problem (docs/newton.md, "Forward
// dynamics"), the Newton solver's counterpart of ForwardDynamicsOcp (the paper's Appendix B):
// per knot the state (q_i, v_i), per stage the actuated torques u_i, with the state equation
//   q_{i+1} = q_i (+) dtau v_i,   v_{i+1} = v_i + dtau FD(q_i, v_i, S^T u_i),
// and the user constraints (22) as the stage's equalities. Eq. (40)'s penalty on the velocity
// differences becomes 1/2 a_i^T Q_a a_i with a_i = FD(q_i, v_i, S^T u_i), equal to it on the
// state equation, so the objective phi + sum_i dtau (L_i + 1/2 a_i^T Q_a a_i) is that of the
// ForwardDynamicsOcp's rollout and both have the same optimum. Like the ForwardDynamicsOcp it
// has no contacts. The Hessians are Gauss-Newton: the curvature of FD in the state equation
// is left out (HessianMode::LagrangianDifferences is refused).

#include <vector>

#include "idmpc/ocp/forward_dynamics_ocp.hpp"
#include "idmpc/ocp/shooting_problem.hpp"

namespace idmpc {

class ForwardDynamicsShootingProblem final : public ShootingProblem {
 public:
  /// `ocp` must outlive this problem; `threads` for the stage derivatives (>= 1; lowered to
  /// the cores and N, see threads()).
  explicit ForwardDynamicsShootingProblem(const ForwardDynamicsOcp& ocp, int threads = 1);

  const ForwardDynamicsOcp& ocp() const { return ocp_; }

  double linearize(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                   LqProblem& lq) override;
  /// GaussNewton only: LagrangianDifferences throws idmpc::Error.
  double linearize(double t, const VectorX& x, double horizon, const ShootingIterate& z,
                   LqProblem& lq, HessianMode mode, const LqSolution& multipliers) override;
  Evaluation evaluate(double t, const VectorX& x, double horizon, const ShootingIterate& z) override;
  const VectorX& inequalityValues(int i) const override { return data_.at(static_cast<size_t>(i)).ineq; }
  const MatrixX& inequalityJacobian(int i) const override { return lin_.at(static_cast<size_t>(i)).Gy; }
  /// S^T u_0, whatever the state and the delay (as the ForwardDynamicsOcp applies it).
  const VectorX& appliedTorque(const VectorX& x, double delay, const ShootingIterate& z) override;
  /// The ForwardDynamicsOcp's U: u_i and mu_i = the LQ's mu_i / dtau.
  void toU(const ShootingIterate& z, const LqSolution& multipliers, double horizon,
           VectorX& U) const override;
  /// The iterate of U of the ForwardDynamicsOcp at the state x: its u_i and their rollout.
  void iterateFromU(const VectorX& x, double horizon, const VectorX& U, ShootingIterate& z) const override;

 private:
  void linearizeStateEquation(int i, double dtau, const ShootingIterate& z, LqStage& s,
                              StateScratch& w) const;

  const ForwardDynamicsOcp& ocp_;
  const ForwardDynamicsStage& stage_;
  const Weight& acceleration_weight_;
  std::vector<StageData> data_;
  std::vector<StageWorkspace> ws_;
  std::vector<StageLinearization> lin_;
  std::vector<double> stage_cost_;
  VectorX c_, tau_;
};

}  // namespace idmpc
