#include "idmpc/ocp/horizon.hpp"

#include "idmpc/error.hpp"
#include "idmpc/ocp/ocp_problem.hpp"

#include <cmath>
#include <string>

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

void OcpProblem::checkSizes(const VectorX& x, const VectorX& U, const char* problem,
                            const char* function) const {
  if (x.size() != dimX() || U.size() != dimU()) {
    fail(problem, "::", function, ": x has ", x.size(), " entries (nq + nv = ", dimX(), "), U has ", U.size(),
         " (dimU = ", dimU(), ")");
  }
}

void OcpProblem::checkFinite(const VectorX& x, const VectorX& U, const char* problem) const {
  checkVector(x, dimX(), (std::string(problem) + ": state x = [q; v]").c_str());
  checkVector(U, dimU(), (std::string(problem) + ": decision vector U").c_str());
}

void checkHorizonSettings(const char* problem, int N, double terminal_ramp) {
  if (N < 1) fail(problem, ": the number of stages N must be at least 1, got ", N);
  if (!(terminal_ramp >= 0.0) || !std::isfinite(terminal_ramp)) {
    fail(problem, ": terminal_ramp must be finite and >= 0 (0: off), got ", terminal_ramp);
  }
}

}  // namespace idmpc
