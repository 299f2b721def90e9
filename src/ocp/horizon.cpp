#include "idmpc/ocp/horizon.hpp"

namespace idmpc {

StateTrajectory::StateTrajectory(const Model& model, int N)
    : q(static_cast<size_t>(N) + 1, neutralConfiguration(model)),
      v(static_cast<size_t>(N) + 1, VectorX::Zero(model.nv)),
      maps(static_cast<size_t>(N)) {
  // Size the maps' blocks now: computeIntervalMaps then writes in place.
  for (int i = 0; i < N; ++i) {
    computeDifferenceTangentMaps(model, q[i], q[i + 1], maps[i]);
  }
}

CostateRecursion::CostateRecursion(int nv)
    : lambda_(VectorX::Zero(nv)), gamma_(VectorX::Zero(nv)), tmp_(VectorX::Zero(nv)) {}

void CostateRecursion::terminal(const Model& model, const StateTrajectory& traj,
                                const VectorX& phi_q, const VectorX& phi_v) {
  applyDq1InverseTranspose(model, traj.maps[traj.N() - 1], phi_q, lambda_);
  gamma_ = phi_v;
}

void CostateRecursion::step(const Model& model, const StateTrajectory& traj, int i, double dtau,
                            const VectorX& h_q, const VectorX& h_v) {
  gamma_ += dtau * (lambda_ + h_v);
  applyDq0Transpose(model, traj.maps[i], lambda_, tmp_);
  tmp_ = dtau * h_q - tmp_;
  applyDq1InverseTranspose(model, traj.maps[i - 1], tmp_, lambda_);
}

}  // namespace idmpc
