#pragma once

// Problems shared by the optimal-control tests: the paper's arm, a 16-chain with 4 passive
// joints, ANYmal on four point feet, and the odd-joint robot with a surface contact and a
// user constraint.

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "idmpc/ocp/constraints.hpp"
#include "idmpc/ocp/cost.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc::test {

/// A nonlinear user constraint for the tests: C = [sin(q_0) + v_1 a_0 + u_0^2 / 10].
class TestConstraint : public EqualityConstraint {
 public:
  int dim() const override { return 1; }
  void value(const KnotPoint& x, Eigen::Ref<VectorX> C) const override {
    C[0] = std::sin(x.q[0]) + x.v[1] * x.a[0] + 0.1 * x.u[0] * x.u[0];
  }
  void addVjp(const KnotPoint& x, const Eigen::Ref<const VectorX>& mu,
              KnotGradient& g) const override {
    g.q[0] += mu[0] * std::cos(x.q[0]);
    g.v[1] += mu[0] * x.a[0];
    g.a[0] += mu[0] * x.v[1];
    g.u[0] += mu[0] * 0.2 * x.u[0];
  }
};

struct OcpCase {
  std::string name;
  std::unique_ptr<Model> model;
  CostSum stage, terminal;
  std::vector<Contact> contacts;
  EqualityConstraints constraints;
};

/// The standing configuration of ANYmal (Table 3 joints, base at 0.48 m).
VectorX anymalStanding(const Model& model);

/// Builds a case by name: "arm", "chain16p4", "anymal", "odd".
/// `nu` is the size of u the torque cost weighs (nv for ID, the actuated count for FD).
OcpCase makeOcpCase(const std::string& name, bool forward_dynamics = false);

/// The gradient test (docs/optimality_conditions.md): every stride-th row of F = F(U, x, t)
/// (horizon T, N stages) times dtau equals the central difference of the augmented cost,
/// to 1e-6 relative. Ocp is InverseDynamicsOcp or ForwardDynamicsOcp.
template <class Ocp>
void expectRowsAreCostGradient(Ocp& ocp, double t, const VectorX& x, double T, int N,
                               const VectorX& U, const VectorX& F, int stride,
                               const std::string& what) {
  const double dtau = T / N, eps = 1e-6;
  for (int k = 0; k < ocp.dimU(); k += stride) {
    VectorX Up = U, Um = U;
    Up[k] += eps;
    Um[k] -= eps;
    const double fd = (ocp.augmentedCost(t, x, T, Up) - ocp.augmentedCost(t, x, T, Um)) / (2 * eps);
    ASSERT_LT(std::abs(fd - dtau * F[k]), 1e-6 * std::max(1.0, std::abs(fd))) << what << " row " << k;
  }
}

}  // namespace idmpc::test
