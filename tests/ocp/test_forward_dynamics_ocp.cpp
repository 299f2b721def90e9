// The optimality conditions of the forward-dynamics formulation (Appendix B) against the
// reduced augmented cost they come from.

#include <gtest/gtest.h>

#include <random>

#include "idmpc/error.hpp"
#include "idmpc/ocp/forward_dynamics_ocp.hpp"
#include "ocp/ocp_fixtures.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

struct FdCase {
  std::string name;
  DerivativeMode mode;
};

void PrintTo(const FdCase& c, std::ostream* os) {
  *os << c.name << (c.mode == DerivativeMode::VectorJacobian ? " (vjp)" : " (matrix)");
}

class FdGradientTest : public ::testing::TestWithParam<FdCase> {};

TEST_P(FdGradientTest, ResidualRowsAreGradientsOfTheAugmentedCost) {
  OcpCase c = makeOcpCase(GetParam().name, true);
  const Model& model = *c.model;
  ForwardDynamicsOcpSettings s;
  s.N = 6;
  s.acceleration_weight = Weight::scaledIdentity(model.nv, 0.005);
  s.derivatives = GetParam().mode;
  ForwardDynamicsOcp ocp(model, c.stage, c.terminal, s, c.constraints);
  std::mt19937 rng(51);
  for (int trial = 0; trial < 3; ++trial) {
    const State st = randomState(model, rng, 0.5);
    VectorX x(ocp.dimX());
    x << st.q, st.v;
    // The odd robot has light links: keep its torques and horizon small so that the rollout
    // stays bounded.
    const bool light = GetParam().name == "odd";
    const VectorX U = randomVector(ocp.dimU(), rng, light ? 0.05 : 2.0);
    const double t = 0.3, T = light ? 0.1 : 0.6, dtau = T / s.N;
    VectorX F;
    ocp.residual(t, x, T, U, F);
    const double eps = 1e-6;
    for (int i = 0; i < s.N; ++i) {
      for (int k = 0; k < ocp.nu(); ++k) {
        const int idx = i * ocp.stageSize() + k;
        VectorX Up = U, Um = U;
        Up[idx] += eps;
        Um[idx] -= eps;
        const double fd = (ocp.augmentedCost(t, x, T, Up) - ocp.augmentedCost(t, x, T, Um)) / (2 * eps);
        ASSERT_LT(std::abs(fd - dtau * F[idx]), 1e-6 * std::max(1.0, std::abs(fd)))
            << "stage " << i << " u[" << k << "]: fd " << fd << " vs dtau*F " << dtau * F[idx];
      }
    }
  }
}

// C/GMRES's relaxed barrier (docs/inequalities.md, "C/GMRES: relaxed barrier") on the FD
// formulation, where u is the variable: torque and velocity limits on the arm (the velocity
// rows reach the u row through the costates and FD_tau), in both derivative modes, with rows
// below zero, between zero and delta and above delta.
TEST(ForwardDynamicsOcp, RelaxedBarrierKeepsTheGradientTest) {
  for (DerivativeMode mode : {DerivativeMode::VectorJacobian, DerivativeMode::FullMatrix}) {
    OcpCase c = makeOcpCase("arm", true);
    const Model& model = *c.model;
    const InequalityConstraints terms = {std::make_shared<TorqueLimits>(model, 1.5),
                                         std::make_shared<JointVelocityLimits>(model)};
    ForwardDynamicsOcpSettings s;
    s.N = 6;
    s.acceleration_weight = Weight::scaledIdentity(model.nv, 0.005);
    s.derivatives = mode;
    s.barrier = {0.05, 0.5};
    ForwardDynamicsOcp ocp(model, c.stage, c.terminal, s, c.constraints, terms);
    ForwardDynamicsOcp plain(model, c.stage, c.terminal, s, c.constraints);
    std::mt19937 rng(53);
    int below_zero = 0, below_delta = 0, above_delta = 0;
    for (int trial = 0; trial < 3; ++trial) {
      const State st = randomState(model, rng, 0.5);
      VectorX x(ocp.dimX());
      x << st.q, st.v;
      const VectorX U = randomVector(ocp.dimU(), rng, 2.0);
      const double t = 0.3, T = 0.6;
      VectorX F, F_plain;
      ocp.residual(t, x, T, U, F);
      plain.residual(t, x, T, U, F_plain);
      EXPECT_GT((F - F_plain).norm(), 1e-6 * F_plain.norm());
      for (int i = 0; i < s.N; ++i) {
        for (double g : ocp.stageData(i).ineq) {
          below_zero += g < 0.0;
          below_delta += g >= 0.0 && g < s.barrier.delta;
          above_delta += g >= s.barrier.delta;
        }
      }
      expectRowsAreCostGradient(ocp, t, x, T, s.N, U, F, 1, "arm fd");
    }
    EXPECT_GT(below_zero, 0);
    EXPECT_GT(below_delta, 0);
    EXPECT_GT(above_delta, 0);
  }
  // Bad barrier parameters name themselves.
  OcpCase c = makeOcpCase("arm", true);
  ForwardDynamicsOcpSettings bad;
  bad.barrier = {1e-2, -1.0};
  EXPECT_THROW(ForwardDynamicsOcp(*c.model, c.stage, c.terminal, bad), Error);
}

// A direct acceleration cost, which the FD formulation differentiates through FD.
TEST(ForwardDynamicsOcp, AccelerationCostGradient) {
  OcpCase c = makeOcpCase("arm", true);
  const Model& model = *c.model;
  c.stage.add("a", std::make_shared<VariableResidual>(KnotVariable::Acceleration, model.nv), Weight::scaledIdentity(model.nv, 0.01));
  ForwardDynamicsOcpSettings s;
  s.N = 5;
  ForwardDynamicsOcp ocp(model, c.stage, c.terminal, s);
  std::mt19937 rng(52);
  const State st = randomState(model, rng, 0.5);
  VectorX x(ocp.dimX());
  x << st.q, st.v;
  const VectorX U = randomVector(ocp.dimU(), rng, 2.0);
  VectorX F;
  ocp.residual(0.0, x, 0.5, U, F);
  for (int idx = 0; idx < ocp.dimU(); ++idx) {
    VectorX Up = U, Um = U;
    Up[idx] += 1e-6;
    Um[idx] -= 1e-6;
    const double fd = (ocp.augmentedCost(0.0, x, 0.5, Up) - ocp.augmentedCost(0.0, x, 0.5, Um)) / 2e-6;
    ASSERT_LT(std::abs(fd - 0.1 * F[idx]), 1e-6 * std::max(1.0, std::abs(fd))) << idx;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, FdGradientTest,
    ::testing::Values(FdCase{"arm", DerivativeMode::VectorJacobian},
                      FdCase{"chain16p4", DerivativeMode::VectorJacobian},
                      FdCase{"odd", DerivativeMode::VectorJacobian},
                      FdCase{"arm", DerivativeMode::FullMatrix},
                      FdCase{"chain16p4", DerivativeMode::FullMatrix},
                      FdCase{"odd", DerivativeMode::FullMatrix}),
    [](const auto& info) {
      return info.param.name +
             (info.param.mode == DerivativeMode::VectorJacobian ? "_vjp" : "_matrix");
    });

// The terminal ramp in the FD formulation: cost and rows weighted alike below the ramp.
TEST(ForwardDynamicsOcp, TerminalRampWeighsCostAndRowsAlike) {
  OcpCase c = makeOcpCase("arm", true);
  const Model& model = *c.model;
  ForwardDynamicsOcpSettings s;
  s.N = 5;
  ForwardDynamicsOcp plain(model, c.stage, c.terminal, s, c.constraints);
  s.terminal_ramp = 1.5;
  ForwardDynamicsOcp ramped(model, c.stage, c.terminal, s, c.constraints);
  std::mt19937 rng(53);
  const State st = randomState(model, rng, 0.5);
  VectorX x(ramped.dimX());
  x << st.q, st.v;
  const VectorX U = randomVector(ramped.dimU(), rng, 2.0);
  const double t = 0.3, T = 0.6;
  VectorX F, F_plain;
  ramped.residual(t, x, T, U, F);
  plain.residual(t, x, T, U, F_plain);
  EXPECT_GT((F - F_plain).norm(), 1e-6 * F_plain.norm());
  expectRowsAreCostGradient(ramped, t, x, T, s.N, U, F, 1, "ramped FD");
}

TEST(ForwardDynamicsOcp, BadInputsAreErrors) {
  OcpCase c = makeOcpCase("arm", true);
  const Model& model = *c.model;
  ForwardDynamicsOcpSettings s;
  s.N = 4;
  s.acceleration_weight = Weight::scaledIdentity(model.nv + 1, 1.0);
  EXPECT_THROW(ForwardDynamicsOcp(model, c.stage, c.terminal, s), Error);
  s.acceleration_weight = Weight::scaledIdentity(model.nv, 1.0);
  CostSum stage = c.stage;
  stage.add("f", std::make_shared<VariableResidual>(KnotVariable::Force, 3), Weight::scaledIdentity(3, 1.0));
  try {
    ForwardDynamicsOcp bad(model, stage, c.terminal, s);
    FAIL() << "force cost accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("contact forces"), std::string::npos) << e.what();
  }
  // The torque weight must have the size of the actuated torques (3 for the arm).
  OcpCase id_case = makeOcpCase("arm", false);
  CostSum id_stage;
  id_stage.add("u", std::make_shared<VariableResidual>(KnotVariable::Torque, 4), Weight::scaledIdentity(4, 1.0));
  EXPECT_THROW(ForwardDynamicsOcp(model, id_stage, c.terminal, s), Error);
  ForwardDynamicsOcp ocp(model, c.stage, c.terminal, s);
  EXPECT_EQ(ocp.dimU(), 4 * 3);
  VectorX x = VectorX::Zero(ocp.dimX());
  VectorX U = VectorX::Zero(ocp.dimU());
  U[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ocp.checkInputs(x, U), Error);
}

}  // namespace
}  // namespace idmpc::test
