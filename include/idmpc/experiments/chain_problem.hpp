#pragma once

// The optimal control problem of the paper's chain experiments (sections 4.1 and 4.2): the
// terminal cost (38) and stage cost (39) around q_ref, with the acceleration penalised
// directly in the ID formulation and through eq. (40) in the FD one.

#include <memory>

#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/ocp/ocp_problem.hpp"
#include "idmpc/ocp/relaxed_barrier.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc::experiments {

struct ChainProblemSettings {
  int N = 30;
  double Qq = 1.0, Qv = 0.1, Qa = 0.005, R = 1e-4;
  bool forward_dynamics = false;
  bool derivatives_vjp = true;
  int threads = 1;  // for the ID formulation's stage evaluations (0: all cores)
  /// > 0: |u_j| <= torque_limit on every actuated joint, as inequality terms
  /// (docs/inequalities.md) that the Newton solver enforces; 0: none.
  double torque_limit = 0.0;
  /// The model's joint velocity limits as inequality terms too.
  bool velocity_limits = false;
  /// The relaxed barrier by which C/GMRES holds those terms (docs/inequalities.md, "C/GMRES:
  /// relaxed barrier"); the Newton solver's interior point ignores it.
  RelaxedBarrier barrier = {};
};

/// The model must outlive the problem.
std::unique_ptr<OcpProblem> makeChainProblem(const Model& model, const VectorX& q_ref,
                                             const ChainProblemSettings& s);

}  // namespace idmpc::experiments
