// The forward-dynamics multiple-shooting problem of docs/newton.md ("Forward dynamics"): its
// linearisation into an LqProblem (a general one: the velocity rows of A and B carry the ABA
// derivatives), its objective and equalities at a trial point.

#include "idmpc/ocp/forward_dynamics_shooting.hpp"

#include <tuple>

#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/util/memory.hpp"

namespace idmpc {

ForwardDynamicsShootingProblem::ForwardDynamicsShootingProblem(const ForwardDynamicsOcp& ocp, int threads)
    : ShootingProblem(ocp.model(), ocp.terminal(), ocp.N(), 0, 0, ocp.nu(), ocp.stage().m(),
                      ocp.stage().inequalities().rows(), threads),
      ocp_(ocp),
      stage_(ocp.stage()),
      acceleration_weight_(ocp.settings().acceleration_weight) {
  if (threads < 1) fail("ForwardDynamicsShootingProblem: threads must be at least 1, got ", threads);
  // Refused before the stages are allocated: one stage's measured bytes times N
  // (docs/layers.md, "Threads").
  checkStageMemory("ForwardDynamicsShootingProblem",
                   "the stage data, workspaces and linearisations",
                   N_,
                   bytesOf([&] {
                     return std::make_tuple(
                         stage_.createData(), stage_.createWorkspace(), stage_.createLinearization());
                   }));
  data_.reserve(static_cast<size_t>(N_));
  ws_.reserve(static_cast<size_t>(N_));
  lin_.reserve(static_cast<size_t>(N_));
  for (int i = 0; i < N_; ++i) {
    data_.push_back(stage_.createData());
    ws_.push_back(stage_.createWorkspace());
    lin_.push_back(stage_.createLinearization());
  }
  stage_cost_.assign(static_cast<size_t>(N_), 0.0);
  c_ = VectorX::Zero(m_);
  tau_ = VectorX::Zero(nv_);
  affine_ = stage_.inequalities().affineRows(KnotLayout(nv_, nu_, 0).a(), nv_);
}

// The configuration rows of ShootingProblem, and v_{i+1} = v_i + dtau a_i(q_i, v_i, u_i)
// linearised through Jid = da_i/d[dq, dv, du]: A's velocity rows [dtau FD_q, I + dtau FD_v],
// B's dtau FD_tau S^T. No Euler structure for the Riccati recursion to exploit.
void ForwardDynamicsShootingProblem::linearizeStateEquation(int i, double dtau, const ShootingIterate& z,
                                                            LqStage& s, StateScratch& w) const {
  const size_t k = static_cast<size_t>(i);
  const int nv = nv_;
  const StageLinearization& l = lin_[k];
  linearizeConfigurationRows(i, dtau, z, s, w);
  s.A.bottomRows(nv) = dtau * l.Jid.leftCols(2 * nv);
  s.A.bottomRightCorner(nv, nv).diagonal().array() += 1.0;
  s.B.bottomRows(nv) = dtau * l.Jid.rightCols(nu_);
  s.euler_dtau = 0.0;
  s.b.tail(nv) = z.v[k] + dtau * data_[k].a - z.v[k + 1];
}

double ForwardDynamicsShootingProblem::linearize(double t, const VectorX& x, double horizon,
                                                 const ShootingIterate& z, LqProblem& lq) {
  checkLinearizeInputs(x, horizon, lq, "ForwardDynamicsShootingProblem::linearize");
  checkIterate(z);
  const double dtau = horizon / N_;
  // The stages are independent given z (docs/newton.md, "Threads").
  auto stage = [&](int i, int thread) {
    const size_t k = static_cast<size_t>(i);
    StageData& d = data_[k];
    d.t = t + i * dtau;
    d.u = z.u[k];
    stage_cost_[k] =
        dtau * stage_.linearize(z.q[k], z.v[k], acceleration_weight_, ws_[k], d, lin_[k], interiorPoint(i, z));
    LqStage& s = lq.stages[k];
    loadCostAndEqualities(lin_[k], dtau, s);
    linearizeStateEquation(i, dtau, z, s, scratch_[static_cast<size_t>(thread)]);
  };
  forEachStage(stage);
  double J = linearizeTerminalAndInitial(t, x, horizon, z, lq);
  for (double L : stage_cost_) J += L;
  return J;
}

double ForwardDynamicsShootingProblem::linearize(double t, const VectorX& x, double horizon,
                                                 const ShootingIterate& z, LqProblem& lq, HessianMode mode,
                                                 const LqSolution&) {
  if (mode != HessianMode::GaussNewton) {
    fail("ForwardDynamicsShootingProblem: only Gauss-Newton Hessians are available for the "
         "forward-dynamics formulation (docs/newton.md, \"Forward dynamics\")");
  }
  return linearize(t, x, horizon, z, lq);
}

ShootingProblem::Evaluation ForwardDynamicsShootingProblem::evaluate(double t, const VectorX& x,
                                                                     double horizon, const ShootingIterate& z) {
  checkVector(x, model_.nq + nv_, "ForwardDynamicsShootingProblem::evaluate: x");
  checkIterate(z);
  const double dtau = horizon / N_;
  Evaluation e;
  for (int i = 0; i < N_; ++i) {
    const size_t k = static_cast<size_t>(i);
    StageData& d = data_[k];
    d.t = t + i * dtau;
    d.u = z.u[k];
    e.cost += dtau * stage_.valueAndEqualities(z.q[k], z.v[k], acceleration_weight_, ws_[k], d, c_);
    e.violation += c_.lpNorm<1>() + configurationViolation(i, dtau, z) +
                   (z.v[k] + dtau * d.a - z.v[k + 1]).lpNorm<1>();
    addInequalities(i, dtau, d.ineq, z, e);
  }
  evaluateTerminalAndInitial(t, x, horizon, z, e);
  return e;
}

const VectorX& ForwardDynamicsShootingProblem::appliedTorque(const VectorX&, double, const ShootingIterate& z) {
  if (z.u.size() != static_cast<size_t>(N_) || z.u[0].size() != nu_) {
    fail("ForwardDynamicsShootingProblem::appliedTorque: the iterate does not fit the problem");
  }
  tau_.setZero();
  for (int k = 0; k < nu_; ++k) tau_[model_.actuated_dofs[k]] = z.u[0][k];
  return tau_;
}

void ForwardDynamicsShootingProblem::toU(const ShootingIterate& z, const LqSolution& multipliers, double horizon,
                                         VectorX& U) const {
  checkIterate(z);
  if (multipliers.mu.size() != static_cast<size_t>(N_)) {
    fail("ForwardDynamicsShootingProblem::toU: the multipliers have ", multipliers.mu.size(), " stages, not ", N_);
  }
  const double dtau = horizon / N_;
  U.resize(ocp_.dimU());
  for (int i = 0; i < N_; ++i) {
    ocp_.u(U, i) = z.u[static_cast<size_t>(i)];
    ocp_.mu(U, i) = multipliers.mu[static_cast<size_t>(i)] / dtau;
  }
}

void ForwardDynamicsShootingProblem::iterateFromU(const VectorX& x, double horizon, const VectorX& U,
                                                  ShootingIterate& z) const {
  checkVector(x, model_.nq + nv_, "ForwardDynamicsShootingProblem::iterateFromU: x");
  if (U.size() != ocp_.dimU()) {
    fail("ForwardDynamicsShootingProblem::iterateFromU: U has ", U.size(), " entries, dimU = ", ocp_.dimU());
  }
  const double dtau = horizon / N_;
  Data data(model_);
  VectorX tau = VectorX::Zero(nv_);
  z = createIterate();
  z.q[0] = x.head(model_.nq);
  z.v[0] = x.tail(nv_);
  for (int i = 0; i < N_; ++i) {
    const size_t k = static_cast<size_t>(i);
    z.u[k] = ocp_.u(U, i);
    for (int j = 0; j < nu_; ++j) tau[model_.actuated_dofs[j]] = z.u[k][j];
    const VectorX& a = aba(model_, data, z.q[k], z.v[k], tau);
    z.q[k + 1] = integrate(model_, z.q[k], VectorX(dtau * z.v[k]));
    z.v[k + 1] = z.v[k] + dtau * a;
  }
}

}  // namespace idmpc
