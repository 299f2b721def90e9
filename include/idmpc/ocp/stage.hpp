#pragma once

// Stage models and stage data (docs/stage_model.md). A stage model holds what defines a stage
// of the horizon: its dynamics (inverse or forward), its cost terms, its user constraints
// and, for the inverse-dynamics formulation, the declared contacts and Baumgarte's gains;
// which contacts are active at a stage, and where, comes from the ContactSchedule. It is
// immutable during an evaluation and may serve every stage and thread. A StageData holds what
// one stage computed: u_i, the constraint values, the cost terms' data and the gradient of the
// stage's Hamiltonian; a StageWorkspace holds the rigid-body passes the evaluation ran on,
// which its costs, constraints and contacts read. One StageData per stage; setup allocates,
// evaluation never does.

#include <memory>
#include <vector>

#include "idmpc/ocp/constraints.hpp"
#include "idmpc/ocp/contact_schedule.hpp"
#include "idmpc/ocp/cost.hpp"
#include "idmpc/ocp/inequalities.hpp"
#include "idmpc/ocp/knot.hpp"
#include "idmpc/ocp/relaxed_barrier.hpp"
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

/// The touch-down rows' scratch (docs/walking.md): the kinematics pass at the next knot
/// (q (+) dtau v, v + dtau a), the integrate Jacobians, the point derivatives and the forces
/// of the touch-down slots as the iterate holds them.
struct TouchdownWorkspace {
  Data data;
  VectorX q_next, v_next, zero, f;
  MatrixX Jq, Jv;
  Matrix3X dp, dpdot, dpddot_dq, dpddot_dv;
  TouchdownWorkspace(const Model& model, int nf);
};

/// The rigid-body passes and the products' scratch of one stage evaluation. The ID problem
/// keeps one per thread (a stage's passes are consumed within its evaluation, and a shared
/// workspace stays in cache), the FD problem one per stage (its ABA pass is reused by the
/// residual's products after the rollout). Sized once.
struct StageWorkspace {
  /// The dynamics pass at the stage's point: RNEA (ID) or ABA (FD), with the derivative
  /// matrices in DerivativeMode::FullMatrix.
  Data dynamics;
  /// The world pass with per-dof columns (computeKinematicsWorld), when a term or a surface
  /// contact reads it; null otherwise.
  std::unique_ptr<Data> world;
  VectorX beta, tmp_f;
  MatrixX dtau_df;
  Matrix3X d3a, d3b, d3c, d3d;
  Matrix6X d6a, d6b, d6c, d6d, Jl;
  /// Made by InverseDynamicsStage::createLinearizationWorkspace for a stage with contacts.
  std::unique_ptr<TouchdownWorkspace> touchdown;

  StageWorkspace(const Model& model, int nf, bool world_pass);
  /// The pass that costs, constraints and contacts read (KnotPoint::data).
  const Data& kinematics() const { return world ? *world : dynamics; }
};

/// What one stage computed (see the file comment): one per stage.
struct StageData {
  double t = 0.0;
  VectorX a, f, u;     // a_i, f_i (inactive contacts' slots zero), u_i
  VectorX tau;         // FD: S^T u_i (nv)
  VectorX Psi, psi;    // Baumgarte's rows (20) and the contact error (10), per declared slot
  VectorX C;           // the user constraints (22)
  VectorX ineq;        // the inequality terms' values g_i >= 0 (docs/inequalities.md)
  /// C/GMRES's relaxed barrier (docs/inequalities.md, "C/GMRES: relaxed barrier"): the
  /// terms' Jacobian over z and the barrier's slopes weight * B'(g_i), per row.
  MatrixX ineq_jacobian;
  VectorX ineq_slope;
  KnotGradient g;      // L_x + the multipliers' products: the stage's Hamiltonian gradient
  CostData cost;

  StageData(const Model& model, int nu, int nf, int m, const CostSum& cost, int ni = 0);
  KnotPoint point(const VectorX& q, const VectorX& v, const StageWorkspace& w) const {
    return {t, q, v, a, u, f, w.kinematics()};
  }
};

class StageInequalities;

/// Stage i of the multiple-shooting problem linearised for a Newton step
/// (InverseDynamicsStage::linearize, docs/newton.md), over y = [dq (tangent), dv, da, df]
/// (3 nv + nf columns), with u_i = ID(q_i, v_i, a_i, f_i) - d condensed out through Jid.
/// The forward-dynamics stage (ForwardDynamicsStage::linearize) fills the same blocks over
/// y = [dq, dv, du] (2 nv + nu columns), with a_i = FD(q_i, v_i, S^T u_i) condensed out:
/// Jid then holds da_i/dy = [FD_q, FD_v, FD_tau S^T], and the equalities are the user
/// constraints alone. Sized once (createLinearization of either stage).
struct StageLinearization {
  MatrixX H;    // the Gauss-Newton Hessian of L_i in y
  VectorX g;    // the gradient of L_i in y
  MatrixX Jid;  // du_i/dy = [ID_q, ID_v, M, ID_f]
  /// The stage's equalities c_i = 0: the passive rows (21) (np), per declared contact
  /// Baumgarte's rows (20) when active or f_c itself when not (nf), the user constraints
  /// (22) (m); and their Jacobian in y.
  VectorX c;
  MatrixX Jc;
  /// The stage's inequalities g_i >= 0 (docs/inequalities.md): their values, their Jacobian
  /// over z and, condensed, over y.
  VectorX gi;
  MatrixX Gz, Gy;
  // Scratch: the Hessian over z = [dq, v, a, u, f] (KnotLayout), the user constraints'
  // Jacobian over z, products (X: condenseCost's), a row's nonzero columns.
  MatrixX Hz, Jz, Hun, HuJ, X;
  KnotGradient row;
  VectorX unit;
  std::vector<int> support;

  /// Jz = the Jacobian of the user constraints over z = [dq, v, a, u, f], row by row from
  /// their vector-Jacobian products with unit vectors (row and unit: scratch).
  void userConstraintJacobian(const EqualityConstraints& constraints, const KnotPoint& x);

  /// The interior point's terms over z before the condensing (docs/inequalities.md,
  /// "Condensing"): with sigma = dual / slack, Hz += Gz^T diag(sigma) Gz and
  /// gz += Gz^T (sigma (gi - slack) - barrier / slack), row by row on each row's nonzeros.
  void addBarrier(const StageInequalities& terms, const Eigen::Ref<const VectorX>& slack,
                  const Eigen::Ref<const VectorX>& dual, double barrier, KnotGradient& gz);
  /// Gy from Gz with z's block [dependent, dependent + Jid.rows()) condensed through Jid (u
  /// in the ID formulation, a in the FD one): Gy = Gz_n + Gz_dep Jid, n the other columns in
  /// their order.
  void condenseInequalities(int dependent);

  StageLinearization() = default;
  /// Zero blocks for ny variables, mc equalities of which m user constraints, ni inequality
  /// rows, at a knot of nv velocities, nu torques and nf forces (z = [dq, v, a, u, f]).
  StageLinearization(int nv, int nu, int nf, int ny, int mc, int m, int ni = 0)
      : H(MatrixX::Zero(ny, ny)),
        g(VectorX::Zero(ny)),
        Jid(MatrixX::Zero(nv, ny)),
        c(VectorX::Zero(mc)),
        Jc(MatrixX::Zero(mc, ny)),
        gi(VectorX::Zero(ni)),
        Gz(MatrixX::Zero(ni, 3 * nv + nu + nf)),
        Gy(MatrixX::Zero(ni, ny)),
        Hz(MatrixX::Zero(3 * nv + nu + nf, 3 * nv + nu + nf)),
        Jz(MatrixX::Zero(m, 3 * nv + nu + nf)),
        Hun(MatrixX::Zero(nv, ny)),
        HuJ(MatrixX::Zero(nv, ny)),
        X(MatrixX::Zero(ny, ny)),
        row(nv, nu, nf),
        unit(VectorX::Zero(m)) {
    support.reserve(static_cast<size_t>(3 * nv + nu + nf));
  }
};

/// The interior point's state of one stage for its linearisation (docs/inequalities.md):
/// slacks and duals (one per inequality row) and the barrier parameter. Null slack: the
/// inequalities are evaluated, not condensed into the cost.
struct InteriorPointTerms {
  const VectorX* slack = nullptr;
  const VectorX* dual = nullptr;
  double barrier = 0.0;
};

/// A stage's inequality terms (docs/inequalities.md) and what the stage needs of them: the
/// rows in the terms' order, and per term its contact, so that the rows of a term on an
/// inactive contact read g = 1 with a zero Jacobian.
class StageInequalities {
 public:
  StageInequalities() = default;
  /// Checks each term against the stage (model, u of nu entries, the declared contacts):
  /// idmpc::Error naming the term otherwise (`who`: the problem).
  StageInequalities(InequalityConstraints terms, const Model& model, int nu, const std::vector<FrameForce>& contacts,
                    const char* who);
  int rows() const { return rows_; }
  const InequalityConstraints& terms() const { return terms_; }
  /// The index among the declared contacts of term k's contact, or -1.
  int termContact(size_t k) const { return contact_.at(k); }
  /// g at x for stage i of `schedule` (null: every contact active).
  void value(const ContactSchedule* schedule, int i, const KnotPoint& x, Eigen::Ref<VectorX> g) const;
  /// The Jacobian over z (rows() x KnotLayout size), overwritten.
  void jacobian(const ContactSchedule* schedule, int i, const KnotPoint& x, Eigen::Ref<MatrixX> Gz) const;
  /// The columns of z where row r may be nonzero (InequalityConstraint::support).
  const int* supportBegin(int r) const { return support_.data() + support_begin_[static_cast<size_t>(r)]; }
  const int* supportEnd(int r) const { return support_.data() + support_begin_[static_cast<size_t>(r) + 1]; }
  /// Per row, 1 where g is affine in the stage's variables y: its term is affine in z
  /// (InequalityConstraint::affine) and reads none of z's columns [dependent, dependent + n),
  /// the block the stage condenses out through the dynamics (u = ID(...) or a = FD(...)).
  std::vector<char> affineRows(int dependent, int n) const;

 private:
  bool dropped(const ContactSchedule* schedule, int i, size_t term) const;
  InequalityConstraints terms_;
  std::vector<int> contact_;  // per term: its contact's index among the declared ones, or -1
  int rows_ = 0;
  std::vector<int> support_, support_begin_;  // per row r: support_[begin_r .. begin_{r+1})
};

/// C/GMRES's relaxed barrier on a stage's inequality terms (docs/inequalities.md, "C/GMRES:
/// relaxed barrier"): the stage cost gains sum_r barrier.value(g_r). This returns that sum,
/// with g at x (stage i of `schedule`, null: every contact active) into d.ineq.
double relaxedBarrierValue(const StageInequalities& terms, const RelaxedBarrier& barrier,
                           const ContactSchedule* schedule, int i, const KnotPoint& x, StageData& d);
/// The same sum's gradient over z added into d.g: G^T (weight B'(g)), with G the terms'
/// Jacobian (into d.ineq_jacobian), the slopes into d.ineq_slope and g into d.ineq. The u
/// block lands in d.g.u: the inverse-dynamics stage carries it into beta (29) with the torque
/// cost's gradient, the forward one has u as its variable.
void addRelaxedBarrierGradient(const StageInequalities& terms, const RelaxedBarrier& barrier,
                               const ContactSchedule* schedule, int i, const KnotPoint& x, StageData& d);

/// The stage model of the inverse-dynamics formulation (the paper's section 3.1): decision
/// variables U_i = [a_i, f_i, eta_i, nu_i, mu_i], torques u_i = ID(q_i, v_i, a_i, f_i) - d,
/// Baumgarte's contact constraints (20) on the active contacts, the passive rows (21) and the
/// user constraints (22).
class InverseDynamicsStage {
 public:
  /// `contacts`: the declared contacts (the schedule's frame forces). The model, the
  /// constraints' objects and the cost's residuals must outlive the stage.
  InverseDynamicsStage(const Model& model, CostSum cost, EqualityConstraints constraints,
                       std::vector<FrameForce> contacts, Baumgarte baumgarte, DerivativeMode mode,
                       InequalityConstraints inequalities = {}, RelaxedBarrier barrier = {});

  const StageLayout& layout() const { return layout_; }
  const Model& model() const { return model_; }
  const CostSum& cost() const { return cost_; }
  const std::vector<FrameForce>& contacts() const { return contacts_; }
  const StageInequalities& inequalities() const { return inequalities_; }
  /// The relaxed barrier by which evaluate and augmentedCost hold the inequality terms
  /// (C/GMRES's residual; the Newton solver's linearize has its interior point instead).
  const RelaxedBarrier& barrier() const { return barrier_; }
  StageData createData() const;
  StageWorkspace createWorkspace() const;

  /// The known generalized force d of InverseDynamicsOcp::setDisturbance (nv).
  void setDisturbance(const VectorX& d);
  const VectorX& disturbance() const { return disturbance_; }

  /// a_i and f_i of stage i from its part Ui of U, an inactive contact's force zeroed.
  void loadVariables(const ContactSchedule& schedule, int i, const Eigen::Ref<const VectorX>& Ui,
                     StageData& d) const;
  /// All of stage i that depends on its own point (after loadVariables): u_i, the kinematics,
  /// Psi_i, C_i and g_i = L_x + ID_x^T beta_i + Psi_x^T eta_i + C_x^T mu_i, with beta_i of (29);
  /// L_i includes the relaxed barrier on the inequality terms (relaxedBarrierValue).
  void evaluate(const ContactSchedule& schedule, int i, const VectorX& q, const VectorX& v,
                const Eigen::Ref<const VectorX>& Ui, StageWorkspace& w, StageData& d) const;
  /// Stage i's term of the augmented cost (23) (after loadVariables), the barrier in L_i: L_i + eta_i^T Psi_i +
  /// nu_i^T Sbar^T u_i + mu_i^T C_i, plus 1/2 (|f_c|^2 + |eta_c|^2) for each inactive slot
  /// (docs/stage_model.md, contact schedule).
  double augmentedCost(const ContactSchedule& schedule, int i, const VectorX& q, const VectorX& v,
                       const Eigen::Ref<const VectorX>& Ui, StageWorkspace& w, StageData& d) const;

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

  /// The sizes of the stage's linearisation: 3 nv + nf variables, np + nf + m equalities.
  int linearizationVariables() const { return 3 * model_.nv + nc_; }
  int linearizationEqualities() const { return layout_.nnu + nc_ + m_; }
  StageLinearization createLinearization() const;
  /// A workspace for linearize and valueAndEqualities (one Data, the world pass in it).
  StageWorkspace createLinearizationWorkspace() const;
  /// Stage i at (q, v) with d.a, d.f and d.t set by the caller: u_i, the cost's gradient and
  /// Gauss-Newton Hessian in y, Jid, and the equalities with their Jacobian (see
  /// StageLinearization), from one world pass with the RNEA derivatives whatever the
  /// stage's DerivativeMode; the inequalities' values and Jacobians, and with `ip` their
  /// interior-point terms condensed into H and g. Returns L_i.
  ///
  /// A touch-down slot (ContactSchedule::touchdown(i, c), docs/walking.md) has the rows
  /// pdot_c(q (+) dtau v, v + dtau a) = 0 instead of f_c = 0, its f_c enters neither the
  /// dynamics nor the cost terms and is held at zero by 1/2 |f_c|^2 in L_i; dtau is the
  /// stage length (needed, > 0, when the schedule has a touch-down at stage i).
  double linearize(const ContactSchedule& schedule, int i, const VectorX& q, const VectorX& v,
                   StageWorkspace& w, StageData& d, StageLinearization& lin,
                   const InteriorPointTerms& ip = {}, double dtau = 0.0) const;
  /// The value L_i and the equalities c_i of linearize without derivatives (a line search's
  /// trial point), the inequalities' values into d.ineq. c: linearizationEqualities() entries.
  double valueAndEqualities(const ContactSchedule& schedule, int i, const VectorX& q,
                            const VectorX& v, StageWorkspace& w, StageData& d,
                            Eigen::Ref<VectorX> c, double dtau = 0.0) const;

  /// Eq. (33): ID(q, v, a, f) - d into `tau` (nv), on w.dynamics, with a and f of d
  /// (loadVariables).
  void torque(const Eigen::Ref<const VectorX>& q, const Eigen::Ref<const VectorX>& v, StageWorkspace& w,
              const StageData& d, VectorX& tau) const;

 private:
  void inverseDynamics(const VectorX& q, const VectorX& v, StageWorkspace& w, StageData& d) const;
  void kinematicsPass(const VectorX& q, const VectorX& v, StageWorkspace& w, const StageData& d) const;
  void userConstraints(const KnotPoint& x, const Eigen::Ref<const VectorX>& Ui, StageData& d,
                       bool products) const;
  void idProducts(const VectorX& v, const Eigen::Ref<const VectorX>& Ui, StageWorkspace& w,
                  StageData& d) const;
  void contactTerms(const ContactSchedule& schedule, int i, const Eigen::Ref<const VectorX>& Ui,
                    StageWorkspace& w, StageData& d, bool products) const;
  void contactValue(const ContactSchedule& schedule, int i, int c, int k, const Data& data,
                    StageData& d) const;
  void contactJacobians(int c, int k, const Data& data, const StageData& d, StageWorkspace& w) const;
  void stageEqualities(const ContactSchedule& schedule, int i, const StageData& d,
                       Eigen::Ref<VectorX> c) const;
  void condenseCost(const KnotGradient& gz, StageLinearization& lin) const;
  bool prepareTouchdowns(const ContactSchedule& schedule, int i, double dtau, StageWorkspace& w,
                         StageData& d) const;
  double touchdownCost(const ContactSchedule& schedule, int i, const StageWorkspace& w,
                       KnotGradient* g, MatrixX* Hz) const;
  void touchdownRows(const ContactSchedule& schedule, int i, const VectorX& q, const VectorX& v,
                     double dtau, StageWorkspace& w, const StageData& d, Eigen::Ref<VectorX> c,
                     StageLinearization* lin) const;
  void equalityJacobian(const ContactSchedule& schedule, int i, const KnotPoint& x, StageWorkspace& w,
                        const StageData& d, StageLinearization& lin) const;

  const Model& model_;
  CostSum cost_;
  EqualityConstraints constraints_;
  std::vector<FrameForce> contacts_;
  StageInequalities inequalities_;
  RelaxedBarrier barrier_;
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
                       DerivativeMode mode, InequalityConstraints inequalities = {},
                       RelaxedBarrier barrier = {});

  int size() const { return nu_ + m_; }
  int nu() const { return nu_; }
  int m() const { return m_; }
  const CostSum& cost() const { return cost_; }
  const StageInequalities& inequalities() const { return inequalities_; }
  /// The relaxed barrier of evaluate and value, as for InverseDynamicsStage.
  const RelaxedBarrier& barrier() const { return barrier_; }
  StageData createData() const;
  StageWorkspace createWorkspace() const;

  /// a_i = FD(q_i, v_i, S^T u_i) by ABA on w.dynamics (the rollout's acceleration).
  const VectorX& acceleration(const VectorX& q, const VectorX& v, const Eigen::Ref<const VectorX>& Ui,
                              StageWorkspace& w, StageData& d) const;
  /// After acceleration: the kinematics, C_i, and g_i = L_x + C_x^T mu_i (a, q, v, u blocks),
  /// L_i with the relaxed barrier on the inequality terms.
  void evaluate(const VectorX& q, const VectorX& v, const Eigen::Ref<const VectorX>& Ui,
                StageWorkspace& w, StageData& d) const;
  /// L_i + mu_i^T C_i (after acceleration), the barrier in L_i.
  double value(const VectorX& q, const VectorX& v, const Eigen::Ref<const VectorX>& Ui, StageWorkspace& w,
               StageData& d) const;
  /// The sizes of the stage's linearisation: 2 nv + nu variables, m equalities.
  int linearizationVariables() const { return 2 * model_.nv + nu_; }
  StageLinearization createLinearization() const;
  /// Stage i at (q, v) with d.u and d.t set by the caller, for the multiple-shooting problem
  /// (docs/newton.md, "Forward dynamics"): a_i = FD by the ABA derivatives, the gradient and
  /// Gauss-Newton Hessian in y = [dq, dv, du] of L_i + 1/2 a_i^T Q_a a_i (Q_a: eq. 40's
  /// weight, empty for none), Jid = da_i/dy, the user constraints with their Jacobian, and
  /// the inequalities as InverseDynamicsStage::linearize gives them. Returns
  /// L_i + 1/2 a_i^T Q_a a_i.
  double linearize(const VectorX& q, const VectorX& v, const Weight& acceleration_weight, StageWorkspace& w,
                   StageData& d, StageLinearization& lin, const InteriorPointTerms& ip = {}) const;
  /// The value and the equalities (m) of linearize without derivatives (the inequalities
  /// into d.ineq).
  double valueAndEqualities(const VectorX& q, const VectorX& v, const Weight& acceleration_weight,
                            StageWorkspace& w, StageData& d, Eigen::Ref<VectorX> c) const;
  /// The rows of F_i after evaluate, with w = gamma_{i+1} + L_a + C_a^T mu_i:
  /// F_i = [L_u + C_u^T mu_i + S FD_tau^T w, C_i]; wdq, wdv, wdtau get FD_q^T w, FD_v^T w,
  /// FD_tau^T w (the first two for the costates).
  void rows(const VectorX& q, const VectorX& v, StageWorkspace& w, StageData& d, const VectorX& gamma_next,
            Eigen::Ref<VectorX> Fi, VectorX& wdq, VectorX& wdv, VectorX& wdtau) const;

 private:
  void setTorque(StageData& d) const;
  void constraintJacobian(const KnotPoint& x, StageLinearization& lin) const;

  const Model& model_;
  CostSum cost_;
  EqualityConstraints constraints_;
  StageInequalities inequalities_;
  RelaxedBarrier barrier_;
  DerivativeMode mode_;
  int nu_, m_ = 0;
  bool kinematics_ = false;
};

/// The terminal knot: phi(t, q_N, v_N), weighted by terminalWeight(T, ramp).
class TerminalStage {
 public:
  TerminalStage(const Model& model, CostSum cost, double ramp);
  StageData createData() const;
  StageWorkspace createWorkspace() const;
  /// The weighted value.
  double value(double t, double horizon, const VectorX& q, const VectorX& v, StageWorkspace& w,
               StageData& d) const;
  /// d.g.q, d.g.v = the weighted gradient.
  void gradient(double t, double horizon, const VectorX& q, const VectorX& v, StageWorkspace& w,
                StageData& d) const;
  /// The weighted gradient into d.g and the weighted Gauss-Newton Hessian over [dq, v] into
  /// H (2 nv x 2 nv, overwritten); Hz: scratch, 3 nv x 3 nv. Returns the weighted value.
  double linearize(double t, double horizon, const VectorX& q, const VectorX& v, StageWorkspace& w,
                   StageData& d, MatrixX& Hz, Eigen::Ref<MatrixX> H) const;

 private:
  void prepare(double t, const VectorX& q, const VectorX& v, StageWorkspace& w, StageData& d) const;
  const Model& model_;
  CostSum cost_;
  double ramp_;
  bool kinematics_ = false;
};

}  // namespace idmpc
