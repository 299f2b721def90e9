#pragma once

// Problems shared by the optimal-control tests: the paper's arm, a 16-chain with 4 passive
// joints, ANYmal on four point feet, and the odd-joint robot with a surface contact and a
// user constraint.

#include <memory>
#include <random>
#include <string>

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

}  // namespace idmpc::test
