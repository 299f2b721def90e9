#pragma once

// Stage models and stage data (docs/stage_model.md). A stage model holds what defines a stage
// of the horizon: its dynamics (inverse or forward), its cost terms, its user constraints
// and, for the inverse-dynamics formulation, the declared contacts and Baumgarte's gains;
// which contacts are active at a stage, and where, comes from the ContactSchedule. It is
// immutable during an evaluation and may serve every stage and thread. A StageData holds what
// one stage computed: its rigid-body passes, u_i, the constraint values, the cost terms' data
// and the gradient of the stage's Hamiltonian. One StageData per stage; setup allocates,
// evaluation never does.

#include <memory>
#include <vector>

#include "idmpc/ocp/constraints.hpp"
#include "idmpc/ocp/contact_schedule.hpp"
#include "idmpc/ocp/cost.hpp"
#include "idmpc/ocp/knot.hpp"
#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// How the stage derivatives are formed: O(n) vector-Jacobian products (the default), or the
/// full derivative matrices multiplied afterwards (the paper's way, for comparison).
enum class DerivativeMode { VectorJacobian, FullMatrix };

/// Offsets of the named blocks inside one stage of U (and, block for block, of F) in the
/// inverse-dynamics formulation: U_i = [a_i, f_i, eta_i, nu_i, mu_i], F_i = [(28), (30), (20),
/// (21), (22)].
struct StageLayout {
  int a = 0, f = 0, eta = 0, nu = 0, mu = 0;       // offsets in U_i
  int na = 0, nf = 0, neta = 0, nnu = 0, nmu = 0;  // sizes
  int size = 0;
};

/// What one stage computed (see the file comment).
struct StageData {
  double t = 0.0;
  /// The dynamics pass at the stage's point: RNEA (ID) or ABA (FD), with the derivative
  /// matrices in DerivativeMode::FullMatrix.
  Data dynamics;
  /// The world pass with per-dof columns (computeKinematicsWorld), when a term or a surface
  /// contact reads it; null otherwise.
  std::unique_ptr<Data> world;
  VectorX a, f, u;     // a_i, f_i (inactive contacts' slots zero), u_i
  VectorX tau;         // FD: S^T u_i (nv)
  VectorX Psi, psi;    // Baumgarte's rows (20) and the contact error (10), per declared slot
  VectorX C;           // the user constraints (22)
  KnotGradient g;      // L_x + the multipliers' products: the stage's Hamiltonian gradient
  CostData cost;
  // Scratch of the products.
  VectorX beta, tmp_f;
  MatrixX dtau_df;
  Matrix3X d3a, d3b, d3c, d3d;
  Matrix6X d6a, d6b, d6c, d6d, Jl;

  StageData(const Model& model, int nu, int nf, int m, bool world_pass, const CostSum& cost);
  /// The pass that costs, constraints and contacts read.
  const Data& kinematics() const { return world ? *world : dynamics; }
  KnotPoint point(const VectorX& q, const VectorX& v) const { return {t, q, v, a, u, f, kinematics()}; }
};

/// The stage model of the inverse-dynamics formulation (the paper's section 3.1): decision
/// variables U_i = [a_i, f_i, eta_i, nu_i, mu_i], torques u_i = ID(q_i, v_i, a_i, f_i) - d,
/// Baumgarte's contact constraints (20) on the active contacts, the passive rows (21) and the
/// user constraints (22).
class InverseDynamicsStage {
 public:
  /// `contacts`: the declared contacts (the schedule's frame forces). The model, the
  /// constraints' objects and the cost's residuals must outlive the stage.
  InverseDynamicsStage(const Model& model, CostSum cost, EqualityConstraints constraints,
                       std::vector<FrameForce> contacts, Baumgarte baumgarte, DerivativeMode mode);

  const StageLayout& layout() const { return layout_; }
  const Model& model() const { return model_; }
  const CostSum& cost() const { return cost_; }
  const std::vector<FrameForce>& contacts() const { return contacts_; }
  StageData createData() const;

  /// The known generalized force d of InverseDynamicsOcp::setDisturbance (nv).
  void setDisturbance(const VectorX& d);
  const VectorX& disturbance() const { return disturbance_; }

  /// a_i and f_i of stage i from its part Ui of U, an inactive contact's force zeroed.
  void loadVariables(const ContactSchedule& schedule, int i, const Eigen::Ref<const VectorX>& Ui,
                     StageData& d) const;
  /// All of stage i that depends on its own point (after loadVariables): u_i, the kinematics,
  /// Psi_i, C_i and g_i = L_x + ID_x^T beta_i + Psi_x^T eta_i + C_x^T mu_i, with beta_i of (29).
  void evaluate(const ContactSchedule& schedule, int i, const VectorX& q, const VectorX& v,
                const Eigen::Ref<const VectorX>& Ui, StageData& d) const;
  /// Stage i's term of the augmented cost (23) (after loadVariables): L_i + eta_i^T Psi_i +
  /// nu_i^T Sbar^T u_i + mu_i^T C_i, plus 1/2 (|f_c|^2 + |eta_c|^2) for each inactive slot
  /// (docs/stage_model.md, contact schedule).
  double augmentedCost(const ContactSchedule& schedule, int i, const VectorX& q, const VectorX& v,
                       const Eigen::Ref<const VectorX>& Ui, StageData& d) const;

  // The rows of F_i (docs/optimality_conditions.md), after evaluate; gamma_next = gamma_{i+1}.
  /// (28): L_a + ID_a^T beta + Psi_a^T eta + C_a^T mu + gamma_{i+1}.
  void accelerationRows(const StageData& d, const VectorX& gamma_next, Eigen::Ref<VectorX> F) const;
  /// (30): L_f + ID_f^T beta + C_f^T mu; an inactive contact's rows are f_c.
  void forceRows(const ContactSchedule& schedule, int i, const StageData& d,
                 const Eigen::Ref<const VectorX>& Ui, Eigen::Ref<VectorX> F) const;
  /// (20): Psi_i; an inactive contact's rows are eta_c.
  void baumgarteRows(const ContactSchedule& schedule, int i, const StageData& d,
                     const Eigen::Ref<const VectorX>& Ui, Eigen::Ref<VectorX> F) const;
  /// (21): Sbar^T u_i, the torques of the passive joints.
  void passiveRows(const StageData& d, Eigen::Ref<VectorX> F) const;
  /// (22): C_i.
  void constraintRows(const StageData& d, Eigen::Ref<VectorX> F) const { F = d.C; }
  /// All of F_i.
  void rows(const ContactSchedule& schedule, int i, const StageData& d, const VectorX& gamma_next,
            const Eigen::Ref<const VectorX>& Ui, Eigen::Ref<VectorX> Fi) const;

  /// Eq. (33): ID(q, v, a, f) - d into `tau` (nv), on d.dynamics, with a and f of d
  /// (loadVariables).
  void torque(const Eigen::Ref<const VectorX>& q, const Eigen::Ref<const VectorX>& v, StageData& d,
              VectorX& tau) const;

 private:
  void inverseDynamics(const VectorX& q, const VectorX& v, StageData& d) const;
  void kinematicsPass(const VectorX& q, const VectorX& v, StageData& d) const;
  void userConstraints(const KnotPoint& x, const Eigen::Ref<const VectorX>& Ui, StageData& d,
                       bool products) const;
  void idProducts(const VectorX& v, const Eigen::Ref<const VectorX>& Ui, StageData& d) const;
  void contactTerms(const ContactSchedule& schedule, int i, const Eigen::Ref<const VectorX>& Ui,
                    StageData& d, bool products) const;

  const Model& model_;
  CostSum cost_;
  EqualityConstraints constraints_;
  std::vector<FrameForce> contacts_;
  Baumgarte baumgarte_;
  DerivativeMode mode_;
  StageLayout layout_;
  int nc_ = 0, m_ = 0;
  bool world_motions_ = false;  // the costs or contacts read world kinematics
  bool world_pass_ = false;     // ... and need the world pass's columns (a separate Data)
  VectorX disturbance_;
  bool has_disturbance_ = false;
};

/// The stage model of the forward-dynamics formulation (the paper's Appendix B): decision
/// variables U_i = [u_i (actuated torques, nu), mu_i (m)], a_i = FD(q_i, v_i, S^T u_i).
class ForwardDynamicsStage {
 public:
  ForwardDynamicsStage(const Model& model, CostSum cost, EqualityConstraints constraints,
                       DerivativeMode mode);

  int size() const { return nu_ + m_; }
  int nu() const { return nu_; }
  int m() const { return m_; }
  const CostSum& cost() const { return cost_; }
  StageData createData() const;

  /// a_i = FD(q_i, v_i, S^T u_i) by ABA on d.dynamics (the rollout's acceleration).
  const VectorX& acceleration(const VectorX& q, const VectorX& v, const Eigen::Ref<const VectorX>& Ui,
                              StageData& d) const;
  /// After acceleration: the kinematics, C_i, and g_i = L_x + C_x^T mu_i (a, q, v, u blocks).
  void evaluate(const VectorX& q, const VectorX& v, const Eigen::Ref<const VectorX>& Ui,
                StageData& d) const;
  /// L_i + mu_i^T C_i (after acceleration).
  double value(const VectorX& q, const VectorX& v, const Eigen::Ref<const VectorX>& Ui, StageData& d) const;
  /// The rows of F_i after evaluate, with w = gamma_{i+1} + L_a + C_a^T mu_i:
  /// F_i = [L_u + C_u^T mu_i + S FD_tau^T w, C_i]; wdq, wdv, wdtau get FD_q^T w, FD_v^T w,
  /// FD_tau^T w (the first two for the costates).
  void rows(const VectorX& q, const VectorX& v, StageData& d, const VectorX& gamma_next,
            Eigen::Ref<VectorX> Fi, VectorX& wdq, VectorX& wdv, VectorX& wdtau) const;

 private:
  const Model& model_;
  CostSum cost_;
  EqualityConstraints constraints_;
  DerivativeMode mode_;
  int nu_, m_ = 0;
  bool kinematics_ = false;
};

/// The terminal knot: phi(t, q_N, v_N), weighted by terminalWeight(T, ramp).
class TerminalStage {
 public:
  TerminalStage(const Model& model, CostSum cost, double ramp);
  StageData createData() const;
  /// The weighted value.
  double value(double t, double horizon, const VectorX& q, const VectorX& v, StageData& d) const;
  /// d.g.q, d.g.v = the weighted gradient.
  void gradient(double t, double horizon, const VectorX& q, const VectorX& v, StageData& d) const;

 private:
  void prepare(double t, const VectorX& q, const VectorX& v, StageData& d) const;
  const Model& model_;
  CostSum cost_;
  double ramp_;
  bool kinematics_ = false;
};

}  // namespace idmpc
