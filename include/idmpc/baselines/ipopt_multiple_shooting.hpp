#pragma once

// The fair Ipopt baseline (docs/experiments.md, "Ipopt transcriptions"): NMPC on the
// multiple-shooting problem of the inverse-dynamics formulation (MultipleShootingProblem, the
// same NLP as the Newton solver's and, at its optimum, C/GMRES's), each horizon problem
// solved by Ipopt with the exact sparse constraint Jacobians of our analytical derivatives.
//
// Variables, knot by knot: [q_i; v_i; a_i; f_i] for i < N, then [q_N; v_N]. Constraints
// g(z) = 0, with the signs for which Ipopt's multipliers (Lagrangian f + lambda^T g) are those
// of the LqProblem (lq_problem.hpp, NewtonSolver::kktResidual):
//   x - [q_0; v_0]                                  (lambda_0, nx rows)
//   per stage i: c_i(q_i, v_i, a_i, f_i)            (mu_i, m rows: passive, contact, user)
//                [q_i + dtau v_i - q_{i+1};
//                 v_i + dtau a_i - v_{i+1}]         (lambda_{i+1}, nx rows)
// Their Jacobian blocks are the LqProblem's: Dx, Dw, A, B, -I. The structure is fixed once:
// Dx and Dw are declared dense (RNEA's derivatives vanish at rest, so the nonzeros of one
// linearisation would not do), A and B by their nonzeros at a first linearisation, which for
// vector-space joints are the constant entries 1 and dtau of the Euler step (an entry that
// ever falls outside this pattern fails the evaluation, and the solve with it).
//
// Objective: J(z) = sum_i dtau L_i + phi(q_N, v_N). Hessian (eval_h): the Gauss-Newton
// Hessian of the costs, block diagonal by stage ([Qxx Qxw; Qxw^T Qww] and Q_N), times
// obj_factor; the constraints' curvature (the second derivatives of inverse dynamics and of
// the contact and user constraints) is left out, so Ipopt's Newton steps are Gauss-Newton
// steps. hessian = LimitedMemory gives Ipopt's L-BFGS instead.
//
// Warm start: the previous solution moved to the new knot times t + i T(t) / N (linear
// interpolation between the old knots; beyond the old horizon the last knot is held), the
// multipliers likewise (mu scaled by the new dtau over the old). The multipliers are given to
// Ipopt (warm_start_init_point) only with warm_start_multipliers. The first solve, and every
// solve without warm_start, starts cold: every knot at x, a = 0, f = 0.
//
// Ipopt's options and termination as IpoptNmpc (ipopt_nmpc.hpp: tol on the scaled NLP error,
// max_iter, MUMPS, at least one iteration per solve), without its watchdog setting.
// Configurations must be vector spaces (nq == nv): a free-flyer root is refused.

#include <memory>

#include "idmpc/baselines/ipopt_nmpc.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/ocp/multiple_shooting.hpp"

namespace idmpc {

enum class IpoptHessian { GaussNewton, LimitedMemory };

struct IpoptMultipleShootingSettings : IpoptNmpcSettings {
  IpoptHessian hessian = IpoptHessian::GaussNewton;
  bool warm_start_multipliers = false;
};

struct IpoptMultipleShootingResult {
  IpoptNmpcStatus status = IpoptNmpcStatus::Failed;
  int iterations = 0;
  double objective = 0.0;  // J at the returned solution
  double violation = 0.0;  // the l1 norm of all equalities there
  /// ||F(U, x, t)||_2 of the InverseDynamicsOcp at the starting point (U its a_i, f_i and
  /// multipliers, MultipleShootingProblem::toU): C/GMRES's residual at the start of an update
  /// (docs/experiments.md); at a cold start with zero multipliers. Not timed; infinite when it
  /// cannot be evaluated.
  double start_residual_norm = 0.0;
  double wall_ms = 0.0;  // wall time of the Ipopt solve(s)
};

class IpoptMultipleShooting {
 public:
  /// Throws idmpc::Error if the model's configuration is not a vector space (a free-flyer or
  /// any joint with nq != nv), or a setting is invalid (as IpoptNmpc). The ocp must outlive
  /// this object.
  explicit IpoptMultipleShooting(InverseDynamicsOcp& ocp, IpoptMultipleShootingSettings settings = {});
  ~IpoptMultipleShooting();
  IpoptMultipleShooting(const IpoptMultipleShooting&) = delete;
  IpoptMultipleShooting& operator=(const IpoptMultipleShooting&) = delete;

  /// The horizon problem at (t, x) with horizon length `horizon`, warm-started (see above).
  /// Never throws for numerical failure (Failed: the starting point is kept as the solution,
  /// its multipliers with it); throws
  /// idmpc::Error on a wrong size or non-finite t, x or horizon (horizon must be > 0).
  IpoptMultipleShootingResult solve(double t, const VectorX& x, double horizon);

  const ShootingIterate& solution() const { return z_; }
  /// The multipliers of the last solve (lambda: x_0 and the state equations, mu: stages).
  const LqSolution& multipliers() const { return y_; }
  /// Eq. (33) at the state (q, v) with the solution's a_0, f_0, the passive entries zero.
  const VectorX& torque(const VectorX& q, const VectorX& v);

  MultipleShootingProblem& problem() { return problem_; }
  const IpoptMultipleShootingSettings& settings() const { return settings_; }

 private:
  void startingPoint(double t, const VectorX& x, double horizon);
  void shift(double t, double horizon);
  double residualNormAt(double t, const VectorX& x, double horizon);
  struct Impl;
  InverseDynamicsOcp& ocp_;
  MultipleShootingProblem problem_;
  IpoptMultipleShootingSettings settings_;
  ShootingIterate z_, shifted_;
  LqSolution y_, shifted_y_;
  double t_ = 0.0, horizon_ = 0.0;
  bool solved_ = false;
  VectorX tau_, U_, F_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace idmpc
