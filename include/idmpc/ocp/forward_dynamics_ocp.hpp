#pragma once

// The conventional forward-dynamics formulation (the paper's Appendix B), beside the
// inverse-dynamics one for comparison. Per stage the decision variables are
// U_i = [u_i (actuated torques, nu), mu_i (user-constraint multipliers, m)], the rollout is
// v_{i+1} = v_i + FD(q_i, v_i, S^T u_i) dtau, q_{i+1} = q_i (+) v_i dtau, and the
// acceleration is penalised through velocity differences, eq. (40):
//   1/(2 dtau^2) (v_{i+1} - v_i)^T Q_a (v_{i+1} - v_i).
// F_i = [L_u + FD_u^T (gamma_{i+1} + L_a + C_a^T mu_i) + C_u^T mu_i (nu), C_i (m)]: a cost
// or constraint may read a_i = FD(q_i, v_i, S^T u_i); the paper's FD problem has none and
// penalises accelerations by eq. (40) alone.

#include <vector>

#include "idmpc/ocp/constraints.hpp"
#include "idmpc/ocp/cost.hpp"
#include "idmpc/ocp/horizon.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/ocp/ocp_problem.hpp"
#include "idmpc/ocp/stage.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

struct ForwardDynamicsOcpSettings {
  int N = 20;
  Weight acceleration_weight;  // Q_a of eq. (40), nv (empty: no penalty)
  DerivativeMode derivatives = DerivativeMode::VectorJacobian;
  /// The terminal cost is weighted by min(1, T / terminal_ramp) for a horizon T (0: always
  /// 1, the paper's problem); see terminalWeight in ocp/horizon.hpp.
  double terminal_ramp = 0.0;
  /// The relaxed barrier of the residual on the inequality terms, as for InverseDynamicsOcp.
  RelaxedBarrier barrier = {};
};

class ForwardDynamicsOcp : public OcpProblem {
 public:
  /// The stage cost may read q, v, a (= FD) and u (nu = the actuated dofs); the paper
  /// penalises accelerations by settings.acceleration_weight (eq. 40). Throws idmpc::Error on
  /// wrong sizes or a cost on contact forces. The inequality terms as for InverseDynamicsOcp.
  ForwardDynamicsOcp(const Model& model,
                     CostSum stage_cost,
                     CostSum terminal_cost,
                     ForwardDynamicsOcpSettings settings,
                     EqualityConstraints constraints = {},
                     InequalityConstraints inequalities = {});

  int dimU() const override { return N_ * stage_size_; }
  /// The stage model, and what stage i computed in the last residual() or augmentedCost().
  const ForwardDynamicsStage& stage() const { return stage_; }
  const TerminalStage& terminal() const { return terminal_; }
  const ForwardDynamicsOcpSettings& settings() const { return settings_; }
  const StageData& stageData(int i) const { return data_.at(static_cast<size_t>(i)); }
  const VectorX& inequalityValues(int i) const override { return stageData(i).ineq; }
  int dimX() const override { return model_.nq + model_.nv; }
  int N() const { return N_; }
  int stageSize() const { return stage_size_; }
  int nu() const { return nu_; }
  const Model& model() const { return model_; }

  void residual(double t, const VectorX& x, double horizon, const VectorX& U,
                VectorX& F) override;
  void predictState(const VectorX& x, const VectorX& U, double h, VectorX& x_next) override;
  const VectorX& appliedTorque(const VectorX&, const VectorX& U) override { return torque(U); }

  /// phi + sum_i (L_i + 1/2 a_i^T Q_a a_i + mu_i^T C_i) dtau along the rollout (L_i with its
  /// relaxed barrier): the reduced
  /// augmented cost whose gradient in u_i is dtau times the rows of F_i.
  double augmentedCost(double t, const VectorX& x, double horizon, const VectorX& U);

  /// S^T u_0: the generalized torque (nv) to apply.
  const VectorX& torque(const VectorX& U);

  const VectorX& q(int i) const { return traj_.q[i]; }
  const VectorX& v(int i) const { return traj_.v[i]; }
  const VectorX& a(int i) const;

  void checkInputs(const VectorX& x, const VectorX& U) const;
  // residual(), augmentedCost(), predictState() and the torques check the sizes of x and U
  // (idmpc::Error); finiteness is the solver's to judge, as a status.

  /// Named blocks of U (or F): u_i (nu actuated torques) and mu_i (user-constraint
  /// multipliers). Throws idmpc::Error on a wrong size or stage.
  Eigen::VectorBlock<VectorX> u(VectorX& U, int i) const { return U.segment(stageOffset(U, i), nu_); }
  Eigen::VectorBlock<const VectorX> u(const VectorX& U, int i) const {
    return U.segment(stageOffset(U, i), nu_);
  }
  Eigen::VectorBlock<VectorX> mu(VectorX& U, int i) const {
    return U.segment(stageOffset(U, i) + nu_, m_);
  }
  Eigen::VectorBlock<const VectorX> mu(const VectorX& U, int i) const {
    return U.segment(stageOffset(U, i) + nu_, m_);
  }

 private:
  void checkSizes(const VectorX& x, const VectorX& U, const char* function) const;
  int stageOffset(const VectorX& U, int i) const;
  void rollout(const VectorX& x, double dtau, const VectorX& U);

  const Model& model_;
  ForwardDynamicsOcpSettings settings_;
  int N_, nu_, m_, stage_size_;
  ForwardDynamicsStage stage_;
  TerminalStage terminal_;
  std::vector<StageData> data_;     // per stage
  std::vector<StageWorkspace> ws_;  // per stage: its ABA pass, reused by the residual's products
  StageData terminal_data_;
  StageWorkspace terminal_ws_;
  Data data_predict_;
  StateTrajectory traj_;
  CostateRecursion costates_;
  VectorX tmp_nv_, wdq_, wdv_, wdtau_, Qa_a_, Qa_a_prev_, hq_, hv_, torque_;
};

}  // namespace idmpc
