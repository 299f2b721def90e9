#pragma once

// The Ipopt baseline of the paper (sec. 4.1): NMPC on the forward-dynamics formulation by
// single shooting, each horizon problem solved by Ipopt with a limited-memory BFGS Hessian.
//
//   min_U J(U) = ForwardDynamicsOcp::augmentedCost(t, x, horizon, U),
//
// U = [u_0; ...; u_{N-1}] the actuated torques of all stages (no user constraints, no
// bounds). The exact gradient is dJ/dU = dtau F with F = ForwardDynamicsOcp::residual and
// dtau = horizon / N. One Ipopt application lives as long as the object; every solve starts
// from the previous solution as it is (warm start without a shift: the sampling period of an
// NMPC loop, 1 ms in the paper, is much shorter than a stage, horizon / N = 50 ms, so the
// previous solution is already a good guess for the next problem).
//
// Ipopt's termination test is on its *scaled* NLP error: with no constraints and no bounds it
// is s ||dJ/dU||_inf <= tol, s = min(1, nlp_scaling_max_gradient / ||dJ/dU(U_start)||_inf)
// (Ipopt's default gradient-based scaling, nlp_scaling_max_gradient = 100). The result reports
// the unscaled ||dJ/dU||_inf at the returned solution.
//
// Ipopt options: hessian_approximation = limited-memory (L-BFGS, Ipopt's defaults: history 6,
// scalar1 initialisation), linear_solver, tol, max_iter, print_level, sb = yes (no banner),
// watchdog_shortened_iter_trigger = 0 (no watchdog, see ipopt_nmpc.cpp); no ipopt.opt file is
// read. Single shooting on the swing-up is badly conditioned (Hessian eigenvalues from 1e-5 to
// 5e3 at a solution on the paper's arm): a cold solve from the hanging arm needs on the order
// of 1e3 iterations, far beyond max_iter = 100; warm-started solves need far fewer.
//
// At least one iteration per solve: a warm start that already meets tol would otherwise be
// returned after 0 iterations, unchanged, and in closed loop the torque u_0 stayed constant for
// tens of control periods (99 ms in the swing-up at tol = 0.005). Ipopt has no minimum
// iteration count, so such a solve is followed by one more of exactly one iteration (max_iter
// = 1, tol far below reach), from the same point; its status is Solved. max_iter = 0 still
// returns the starting point.
//
// The Ipopt headers are not needed by users of this header; link idmpc::idmpc_ipopt.

#include <memory>
#include <string>

#include "idmpc/ocp/forward_dynamics_ocp.hpp"
#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

struct IpoptNmpcSettings {
  double tol = 0.005;              // Ipopt "tol" (the paper's 0.005)
  int max_iter = 100;              // Ipopt "max_iter"
  int print_level = 0;             // Ipopt "print_level" (0..12)
  std::string linear_solver = "mumps";
  bool warm_start = true;          // start from the previous solution (else from U = 0)
};

/// Solved: Ipopt met tol (or its "acceptable" level); MaxIterations: max_iter reached (the
/// last iterate is kept); Failed: any other outcome (the solution is reset to the initial
/// guess of the solve if the last iterate is not finite).
enum class IpoptNmpcStatus { Solved, MaxIterations, Failed };

struct IpoptNmpcResult {
  IpoptNmpcStatus status = IpoptNmpcStatus::Failed;
  int iterations = 0;          // Ipopt iterations
  double objective = 0.0;      // J at the returned solution
  double gradient_norm = 0.0;  // ||dtau F||_inf at the returned solution (unscaled)
  /// ||F||_2 at the point the solve started from (the previous solution at the new t and x):
  /// what ControlOutput::residual_norm is for C/GMRES (docs/experiments.md). Not timed.
  double start_residual_norm = 0.0;
  double wall_ms = 0.0;        // wall time of the Ipopt solve (OptimizeTNLP)
};

class IpoptNmpc {
 public:
  /// Throws idmpc::Error if the ocp has user constraints (not supported by this baseline) or
  /// a setting is invalid (tol <= 0, max_iter < 0, print_level outside 0..12, or an option
  /// Ipopt rejects). The ocp must outlive this object.
  explicit IpoptNmpc(ForwardDynamicsOcp& ocp, IpoptNmpcSettings settings = {});
  ~IpoptNmpc();
  IpoptNmpc(const IpoptNmpc&) = delete;
  IpoptNmpc& operator=(const IpoptNmpc&) = delete;

  /// Solves the horizon problem at (t, x) with horizon length `horizon`; never throws for
  /// numerical failure (returns Failed), throws idmpc::Error on wrong sizes or non-finite
  /// t, x or horizon (horizon must be > 0).
  IpoptNmpcResult solve(double t, const VectorX& x, double horizon);

  /// U (ocp.dimU()).
  const VectorX& solution() const { return U_; }
  /// Sets the initial guess of the next solve; throws idmpc::Error on a wrong size or a
  /// non-finite entry.
  void setSolution(const VectorX& U);
  /// ocp.torque(U): S^T u_0, nv entries.
  const VectorX& torque();

  const IpoptNmpcSettings& settings() const { return settings_; }

 private:
  int oneMoreIteration();
  struct Impl;
  ForwardDynamicsOcp& ocp_;
  IpoptNmpcSettings settings_;
  VectorX U_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace idmpc
