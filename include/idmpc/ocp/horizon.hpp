#pragma once

// What both formulations share over the horizon: the state rollout (31)-(32) and the costate
// recursion (24)-(27) (docs/optimality_conditions.md, rollout and costates).

#include <vector>

#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// The states q_0 .. q_N, v_0 .. v_N of a horizon of N stages, and the tangent maps (Dm^T,
/// Dp^-T) of its N intervals (q_i, q_{i+1}), which the costate recursion applies.
struct StateTrajectory {
  std::vector<VectorX> q, v;
  std::vector<DifferenceTangentMaps> maps;

  StateTrajectory() = default;
  /// Sizes everything once, so that rollouts allocate nothing.
  StateTrajectory(const Model& model, int N);
  int N() const { return static_cast<int>(maps.size()); }
};

/// The rollout (31)-(32) from x = [q_0; v_0]: for i = 0 .. N-1,
///   a_i = acceleration(i, q_i, v_i),  q_{i+1} = q_i (+) dtau v_i,  v_{i+1} = v_i + dtau a_i.
/// `acceleration` returns the stage's acceleration (nv): the decision variable a_i in the
/// inverse-dynamics formulation, FD(q_i, v_i, S^T u_i) in the forward one. `step` is scratch
/// (nv). The tangent maps are not computed here (see computeIntervalMaps).
template <class Acceleration>
void rollout(const Model& model, const VectorX& x, double dtau, Acceleration&& acceleration,
             StateTrajectory& traj, VectorX& step) {
  traj.q[0] = x.head(model.nq);
  traj.v[0] = x.tail(model.nv);
  for (int i = 0; i < traj.N(); ++i) {
    const VectorX& a = acceleration(i, traj.q[i], traj.v[i]);
    step = dtau * traj.v[i];
    integrate(model, traj.q[i], step, traj.q[i + 1]);
    traj.v[i + 1] = traj.v[i] + dtau * a;
  }
}

/// The weight of the terminal cost for the horizon T: min(1, T / ramp), or 1 when ramp is 0.
/// As T -> 0 a full terminal cost turns the problem's optimum into a feedback of gain about
/// w_phi / w_a on the velocity error (w_phi the terminal velocity weight, w_a the acceleration
/// weight: the only way to meet phi in a vanishing time), far above what a controller sampled
/// at dt can apply stably (about 2 / dt); the ramp bounds it by sqrt(w_phi / (w_a ramp)) / 2.
/// docs/optimality_conditions.md, "Terminal cost at short horizons".
inline double terminalWeight(double horizon, double ramp) {
  return ramp > 0.0 && horizon < ramp ? horizon / ramp : 1.0;
}

/// The tangent maps of interval i, from q_i and q_{i+1} (after the rollout).
inline void computeIntervalMaps(const Model& model, int i, StateTrajectory& traj) {
  computeDifferenceTangentMaps(model, traj.q[i], traj.q[i + 1], traj.maps[i]);
}

/// The costate recursion (24)-(27), backward from the terminal knot, with the print's typos
/// mended. With h_q, h_v the stage's derivatives of the Hamiltonian in q (tangent) and v
/// (L_x plus the multipliers' and the dynamics' products):
///   lambda_N = Dp(q_N, q_{N-1})^-T phi_q,        gamma_N = phi_v,
///   lambda_i = Dp(q_i, q_{i-1})^-T [ -Dm(q_{i+1}, q_i)^T lambda_{i+1} + dtau h_q ],
///   gamma_i  = gamma_{i+1} + dtau (lambda_{i+1} + h_v),            i = N-1 .. 1.
/// The rows of stage i read gamma_{i+1} (and, in the FD formulation, lambda_{i+1} through
/// gamma), so a caller assembles stage i's rows before the step from i+1 to i.
class CostateRecursion {
 public:
  CostateRecursion() = default;
  explicit CostateRecursion(int nv);

  /// lambda_N and gamma_N from the terminal cost's gradient (phi_q tangent, phi_v).
  void terminal(const Model& model, const StateTrajectory& traj, const VectorX& phi_q,
                const VectorX& phi_v);
  /// From (lambda_{i+1}, gamma_{i+1}) to (lambda_i, gamma_i), for 1 <= i <= N-1.
  void step(const Model& model, const StateTrajectory& traj, int i, double dtau,
            const VectorX& h_q, const VectorX& h_v);

  const VectorX& lambda() const { return lambda_; }
  const VectorX& gamma() const { return gamma_; }
  /// For a term of gamma that is not of the form dtau h_v (the FD formulation's
  /// acceleration penalty (40), which couples v_{i-1}, v_i and v_{i+1}).
  VectorX& gamma() { return gamma_; }

 private:
  VectorX lambda_, gamma_, tmp_;
};

}  // namespace idmpc
