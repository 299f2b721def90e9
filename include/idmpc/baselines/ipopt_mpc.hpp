#pragma once

// The Ipopt baseline as an MpcSolver (docs/newton.md, "One solver interface"), so that it runs
// in NmpcController like C/GMRES and the Newton iteration: every update solves the horizon
// problem at the measured state by Ipopt, with the horizon of eq. (37). The formulation picks
// the transcription (docs/experiments.md, "Ipopt transcriptions"):
//   * an InverseDynamicsOcp: its multiple-shooting problem with exact sparse Jacobians and the
//     Gauss-Newton Hessian (IpoptMultipleShooting);
//   * a ForwardDynamicsOcp: the paper's single shooting over the torques with L-BFGS
//     (IpoptNmpc).
// initialize() only stores the guess: every update is a full solve from the previous solution.
// A failed solve is a NonFinite status (the controller's safe torque). A delay (eq. 34) is not
// supported: appliedTorque with delay > 0 is an idmpc::Error.

#include <memory>

#include "idmpc/baselines/ipopt_multiple_shooting.hpp"
#include "idmpc/baselines/ipopt_nmpc.hpp"
#include "idmpc/ocp/forward_dynamics_ocp.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/solvers/horizon_law.hpp"
#include "idmpc/solvers/mpc_solver.hpp"

namespace idmpc {

struct IpoptMpcSettings {
  /// Ipopt needs a horizon > 0: the floor is 1e-6 s.
  HorizonLaw horizon{1.0, 1.0, 1e-6};
  IpoptMultipleShootingSettings ipopt;  ///< the single-shooting solve uses its IpoptNmpcSettings part
};

class IpoptMpc final : public MpcSolver {
 public:
  /// The multiple-shooting transcription of `ocp` (which must outlive the solver).
  IpoptMpc(InverseDynamicsOcp& ocp, IpoptMpcSettings settings);
  /// The single-shooting transcription of `ocp` (which must outlive the solver).
  IpoptMpc(ForwardDynamicsOcp& ocp, IpoptMpcSettings settings);
  ~IpoptMpc() override;

  int dimX() const override { return nx_; }
  bool initialized() const override { return initialized_; }
  double horizon(double t) const override { return settings_.horizon.at(t); }
  using MpcSolver::initialize;
  /// Stores U0 as the single-shooting guess (empty: U = 0; the multiple-shooting solve starts
  /// cold, every knot at x) and makes the solver ready.
  SolverStatus initialize(double t0, const VectorX& x0, const VectorX& U0) override;
  SolverStatus update(double t, const VectorX& x) override;
  const VectorX& appliedTorque(const VectorX& x, double delay) override;
  double residualNorm() const override { return residual_norm_; }
  int lastIterations() const override { return iterations_; }

  /// The transcription behind it (one of the two is null).
  IpoptMultipleShooting* multipleShooting() { return multiple_.get(); }
  IpoptNmpc* singleShooting() { return single_.get(); }

 private:
  IpoptMpc(const Model& model, IpoptMpcSettings settings);  // the checks and sizes both share

  IpoptMpcSettings settings_;
  int nq_, nx_;
  std::unique_ptr<IpoptMultipleShooting> multiple_;
  std::unique_ptr<IpoptNmpc> single_;
  VectorX tau_;
  double residual_norm_ = 0.0;
  int iterations_ = 0;
  bool initialized_ = false;
};

/// The transcription of ocp's formulation: an InverseDynamicsOcp or a ForwardDynamicsOcp
/// (another OcpProblem is an idmpc::Error).
std::unique_ptr<IpoptMpc> makeIpoptMpc(OcpProblem& ocp, const IpoptMpcSettings& settings);

}  // namespace idmpc
