#pragma once

// The inverse-dynamics formulation of the discretised optimal control problem (the paper's
// section 3.1, eqs. 15-32, with the conventions of docs/conventions.md and the conditions of
// docs/optimality_conditions.md).
//
// Per stage i = 0 .. N-1 the decision variables are U_i = [a_i, f_i, eta_i, nu_i, mu_i]:
// accelerations (nv), contact forces (nc), Baumgarte multipliers (nc), passive-torque
// multipliers (np) and user-constraint multipliers (m). The residual has the same layout:
// F_i = [(28) nv, (30) nc, (20) nc, (21) np, (22) m].

#include <memory>
#include <string>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/ocp/constraints.hpp"
#include "idmpc/ocp/contact_schedule.hpp"
#include "idmpc/ocp/cost.hpp"
#include "idmpc/ocp/horizon.hpp"
#include "idmpc/ocp/ocp_problem.hpp"
#include "idmpc/ocp/stage.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/model.hpp"
#include "idmpc/util/parallel_for.hpp"

namespace idmpc {

/// The norms the paper's Fig. 5 shows: of F in total, of the Baumgarte rows (20), of all the
/// other rows, and of the passive rows (21) alone.
struct ResidualNorms {
  double total = 0.0, baumgarte = 0.0, without_baumgarte = 0.0, passive = 0.0;
};

struct InverseDynamicsOcpSettings {
  int N = 20;                        // stages
  /// The contacts the problem may use, each with its initial reference. All are active at
  /// every stage until changed through InverseDynamicsOcp::contactSchedule().
  std::vector<Contact> contacts;
  Baumgarte baumgarte;
  DerivativeMode derivatives = DerivativeMode::VectorJacobian;
  /// The terminal cost is weighted by min(1, T / terminal_ramp) for a horizon T (0: always
  /// 1, the paper's problem); see terminalWeight in ocp/horizon.hpp.
  double terminal_ramp = 0.0;
  /// Threads for the stage evaluations of one residual (0: all hardware threads), lowered to
  /// the hardware threads and to N (teamSize, docs/layers.md, "Threads"). Stages are
  /// independent once the rollout is done and each has its own StageData; user constraints
  /// must then be safe to call concurrently.
  int threads = 1;
  /// The relaxed barrier by which residual() and augmentedCost() hold the inequality terms
  /// (docs/inequalities.md, "C/GMRES: relaxed barrier"); the Newton solver ignores it.
  RelaxedBarrier barrier = {};
};

template <class Vector>
class IdBlocks;

class InverseDynamicsOcp : public OcpProblem {
 public:
  /// The model, costs and constraints must outlive the problem. Throws idmpc::Error on
  /// wrong sizes, unknown frames, or a terminal cost that reads controls. The inequality
  /// terms g(x) >= 0 (docs/inequalities.md) belong to every stage; the multiple-shooting
  /// problem and the Newton solver enforce them by an interior point method, the residual F
  /// of C/GMRES by the relaxed barrier settings.barrier in the stage cost (a bad barrier:
  /// idmpc::Error naming it).
  InverseDynamicsOcp(const Model& model,
                     CostSum stage_cost,
                     CostSum terminal_cost,
                     InverseDynamicsOcpSettings settings,
                     EqualityConstraints constraints = {},
                     InequalityConstraints inequalities = {});

  int dimU() const override { return N_ * stage_.layout().size; }
  int dimX() const override { return model_.nq + model_.nv; }
  int N() const { return N_; }
  const StageLayout& layout() const { return stage_.layout(); }
  const Model& model() const { return model_; }
  const InverseDynamicsOcpSettings& settings() const { return settings_; }
  /// The number of threads the stage evaluations use (settings' threads after teamSize).
  int threads() const { return pool_ ? pool_->threads() : 1; }
  /// The stage model every stage uses, and what stage i (0 .. N-1) computed in the last
  /// residual() or augmentedCost(): u_i, Psi_i, C_i, the Hamiltonian gradient, the cost
  /// terms' data. (The rigid-body passes live in per-thread workspaces.)
  const InverseDynamicsStage& stage() const { return stage_; }
  const StageData& stageData(int i) const { return data_.at(static_cast<size_t>(i)); }
  const VectorX& inequalityValues(int i) const override { return stageData(i).ineq; }
  /// The terminal knot's cost, weighted by terminalWeight(T, terminal_ramp).
  const TerminalStage& terminal() const { return terminal_; }

  /// A known generalized force d (nv) acting on the robot besides the torques and the contact
  /// forces, for example an estimate of an unmodelled weight: the dynamics become
  /// M a + h = S^T u + J^T f + d, so every stage's torque is u = ID(q, v, a, f) - d, in the
  /// passive rows (21), the costs and eq. (33). Zero by default. Throws idmpc::Error for a
  /// wrong size or a non-finite entry.
  void setDisturbance(const VectorX& d);
  const VectorX& disturbance() const { return stage_.disturbance(); }

  void residual(double t, const VectorX& x, double horizon, const VectorX& U,
                VectorX& F) override;
  void predictState(const VectorX& x, const VectorX& U, double h, VectorX& x_next) override;
  /// Eq. (33) with the passive entries set to zero: what the actuators can apply.
  const VectorX& appliedTorque(const VectorX& x, const VectorX& U) override;

  /// The augmented cost of eq. (23) with the state eliminated by the rollout (31)-(32) and u
  /// by inverse dynamics, the multipliers held (L_i with its relaxed barrier): phi + sum_i (L_i + eta_i^T Psi_i +
  /// nu_i^T Sbar^T u_i + mu_i^T C_i) dtau. Its gradient in a_i, f_i is dtau times rows
  /// (28), (30): the test of docs/optimality_conditions.md (gradient test).
  double augmentedCost(double t, const VectorX& x, double horizon, const VectorX& U);

  /// Eq. (33): u = ID(q, v, a_0, f_0), all nv entries (the passive ones ~ 0 at a solution).
  const VectorX& torque(const Eigen::Ref<const VectorX>& q, const Eigen::Ref<const VectorX>& v,
                        const VectorX& U);

  /// Norms of the blocks of F (see ResidualNorms).
  ResidualNorms residualNorms(const VectorX& F) const;

  // After residual() or augmentedCost(): the rollout and what each stage computed.
  const VectorX& q(int i) const { return traj_.q[i]; }  // i = 0 .. N
  const VectorX& v(int i) const { return traj_.v[i]; }
  const VectorX& u(int i) const { return data_[i].u; }  // i = 0 .. N-1
  /// The original contact error psi (10) of stage i (nc entries).
  const VectorX& contactError(int i) const { return data_[i].psi; }
  /// max_i ||psi_i|| over the horizon.
  double maxContactError() const;
  const std::vector<FrameForce>& frameForces() const { return stage_.contacts(); }

  /// Which contacts are active at each stage and their references. Change it between
  /// residual evaluations (not during one); nothing is reallocated.
  ContactSchedule& contactSchedule() { return schedule_; }
  const ContactSchedule& contactSchedule() const { return schedule_; }

  /// Throws idmpc::Error if x, U have the wrong size or a non-finite entry.
  void checkInputs(const VectorX& x, const VectorX& U) const;
  // residual(), augmentedCost(), predictState() and the torques check the sizes of x and U
  // (idmpc::Error); finiteness is the solver's to judge, as a status.

  /// Named access to U, or to F (same layout): blocks(U).a(i), blocks(U).f(i, "LF_FOOT"), ...
  IdBlocks<VectorX> blocks(VectorX& U) const;
  IdBlocks<const VectorX> blocks(const VectorX& U) const;

 private:
  void checkSizes(const VectorX& x, const VectorX& U, const char* function) const;
  Eigen::VectorBlock<const VectorX> stageVector(const VectorX& U, int i) const {
    return U.segment(i * stage_.layout().size, stage_.layout().size);
  }
  void rollout(const VectorX& x, double dtau, const VectorX& U);
  void evaluateStage(int i, double ti, const VectorX& U, StageWorkspace& w);

  const Model& model_;
  InverseDynamicsOcpSettings settings_;
  int N_;
  ContactSchedule schedule_;
  InverseDynamicsStage stage_;
  TerminalStage terminal_;
  std::vector<StageData> data_;       // per stage
  std::vector<StageWorkspace> ws_;    // per thread: the passes a stage evaluation runs on
  StageData terminal_data_, scratch_;  // the terminal knot; torque()
  StageWorkspace terminal_ws_;
  StateTrajectory traj_;  // q_i, v_i and the intervals' tangent maps
  CostateRecursion costates_;
  std::unique_ptr<ParallelFor> pool_;
  VectorX tmp_nv_, applied_, torque_;
};

/// The blocks of one stage of U (or F) by name, for Vector = VectorX (writable) or const
/// VectorX. Every index is checked (idmpc::Error); the blocks are Eigen segments of U.
template <class Vector>
class IdBlocks {
 public:
  IdBlocks(const InverseDynamicsOcp& ocp, Vector& U) : ocp_(ocp), U_(U) {
    if (U.size() != ocp.dimU()) {
      fail("InverseDynamicsOcp::blocks: the vector has ", U.size(), " entries, dimU = ", ocp.dimU());
    }
  }
  /// a_i (nv).
  auto a(int i) const { return U_.segment(offset(i) + layout().a, layout().na); }
  /// f_i of all declared contacts (ContactSchedule::dim()), or of contact c / on a frame.
  auto f(int i) const { return U_.segment(offset(i) + layout().f, layout().nf); }
  auto f(int i, int c) const { return U_.segment(offset(i) + layout().f + contactOffset(c), contactSize(c)); }
  auto f(int i, const std::string& frame) const { return f(i, ocp_.contactSchedule().index(frame)); }
  /// eta_i, the Baumgarte multipliers, the same way.
  auto eta(int i) const { return U_.segment(offset(i) + layout().eta, layout().neta); }
  auto eta(int i, int c) const { return U_.segment(offset(i) + layout().eta + contactOffset(c), contactSize(c)); }
  /// nu_i (the passive-torque multipliers) and mu_i (the user constraints').
  auto nu(int i) const { return U_.segment(offset(i) + layout().nu, layout().nnu); }
  auto mu(int i) const { return U_.segment(offset(i) + layout().mu, layout().nmu); }

 private:
  const StageLayout& layout() const { return ocp_.layout(); }
  int offset(int i) const {
    if (i < 0 || i >= ocp_.N()) fail("InverseDynamicsOcp::blocks: stage ", i, " out of range (N = ", ocp_.N(), ")");
    return i * layout().size;
  }
  int contactOffset(int c) const { return ocp_.contactSchedule().offset(c); }
  int contactSize(int c) const { return contactDim(ocp_.contactSchedule().contact(c).type); }
  const InverseDynamicsOcp& ocp_;
  Vector& U_;
};

using ConstIdBlocks = IdBlocks<const VectorX>;

inline IdBlocks<VectorX> InverseDynamicsOcp::blocks(VectorX& U) const { return {*this, U}; }
inline IdBlocks<const VectorX> InverseDynamicsOcp::blocks(const VectorX& U) const {
  return {*this, U};
}

}  // namespace idmpc
