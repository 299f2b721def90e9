// The contact schedule: contacts that switch along the horizon, with references per stage.
// The gradient test of the optimality conditions (docs/optimality_conditions.md, gradient
// test) holds with inactive slots; an inactive contact applies no force; the named blocks
// address the right entries of U.

#include <gtest/gtest.h>

#include <random>

#include "idmpc/error.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "ocp/ocp_fixtures.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

/// A gait-like schedule on ANYmal's four feet (N = 6): LF lifts off at stage 2 and lands at
/// stage 4 somewhere else, RH is in the air at stage 0, and every stance reference differs
/// from stage to stage.
void makeGaitSchedule(ContactSchedule& s, std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-0.03, 0.03);
  const int lf = s.index("LF_FOOT"), rh = s.index("RH_FOOT");
  for (int i = 0; i < s.numStages(); ++i) {
    for (int c = 0; c < s.numContacts(); ++c) {
      s.setPointReference(i, c, s.pointReference(i, c) + Vec3(d(rng), d(rng), d(rng)));
    }
  }
  s.setActive(2, lf, false);
  s.setActive(3, lf, false);
  for (int i = 4; i < s.numStages(); ++i) {
    s.setPointReference(i, lf, s.pointReference(i, lf) + Vec3(0.1, 0.0, 0.0));
  }
  s.setActive(0, rh, false);
}

class ScheduleGradientTest : public ::testing::TestWithParam<DerivativeMode> {};

TEST_P(ScheduleGradientTest, ResidualRowsAreGradientsOfTheAugmentedCost) {
  OcpCase c = makeOcpCase("anymal");
  const Model& model = *c.model;
  InverseDynamicsOcpSettings s;
  s.N = 6;
  s.contacts = c.contacts;
  s.baumgarte = {20.0, 400.0};
  s.derivatives = GetParam();
  InverseDynamicsOcp ocp(model, c.stage, c.terminal, s, c.constraints);
  std::mt19937 rng(43);
  makeGaitSchedule(ocp.contactSchedule(), rng);
  const StageLayout& L = ocp.layout();
  const State st = randomState(model, rng, 0.5);
  VectorX x(ocp.dimX());
  x << anymalStanding(model), st.v;
  VectorX U = randomVector(ocp.dimU(), rng);
  for (int i = 0; i < s.N; ++i) ocp.blocks(U).f(i) *= 50.0;
  const double t = 0.3, T = 0.6, dtau = T / s.N;
  VectorX F;
  ocp.residual(t, x, T, U, F);
  const double eps = 1e-6;
  for (int i = 0; i < s.N; ++i) {
    for (int blk = 0; blk < 2; ++blk) {
      const int off = i * L.size + (blk == 0 ? L.a : L.f);
      const int n = blk == 0 ? L.na : L.nf;
      for (int k = 0; k < n; ++k) {
        VectorX Up = U, Um = U;
        Up[off + k] += eps;
        Um[off + k] -= eps;
        const double fd = (ocp.augmentedCost(t, x, T, Up) - ocp.augmentedCost(t, x, T, Um)) / (2 * eps);
        ASSERT_NEAR(fd, dtau * F[off + k], 1e-6 * std::max(1.0, std::abs(fd)))
            << "stage " << i << (blk == 0 ? " a" : " f") << "[" << k << "]";
      }
    }
  }
  // An inactive slot's rows are its own variables: f_c and eta_c.
  const ConstIdBlocks Fb = ocp.blocks(std::as_const(F)), Ub = ocp.blocks(std::as_const(U));
  const int lf = ocp.contactSchedule().index("LF_FOOT");
  EXPECT_EQ((Fb.f(2, lf) - Ub.f(2, lf)).norm(), 0.0);
  EXPECT_EQ((Fb.eta(3, lf) - Ub.eta(3, lf)).norm(), 0.0);
  EXPECT_GT(ocp.contactError(2).norm(), 0.0);
  EXPECT_EQ(ocp.contactError(2).segment<3>(ocp.contactSchedule().offset(lf)).norm(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Modes, ScheduleGradientTest,
                         ::testing::Values(DerivativeMode::VectorJacobian, DerivativeMode::FullMatrix),
                         [](const auto& info) {
                           return info.param == DerivativeMode::VectorJacobian ? "vjp" : "matrix";
                         });

TEST(ContactSchedule, InactiveContactAppliesNoForce) {
  OcpCase c = makeOcpCase("anymal");
  const Model& model = *c.model;
  InverseDynamicsOcpSettings s;
  s.N = 3;
  s.contacts = c.contacts;
  InverseDynamicsOcp ocp(model, c.stage, c.terminal, s);
  std::mt19937 rng(5);
  const State st = randomState(model, rng, 0.5);
  VectorX x(ocp.dimX());
  x << st.q, st.v;
  VectorX U = randomVector(ocp.dimU(), rng);
  VectorX F;
  ContactSchedule& sched = ocp.contactSchedule();
  const int lh = sched.index("LH_FOOT");
  sched.setActive(1, lh, false);
  ocp.residual(0.0, x, 0.3, U, F);
  // u_1 = ID(q_1, v_1, a_1, f_1) with LH's force left out, by an independent RNEA call.
  std::vector<FrameForce> three;
  VectorX f3(9);
  int k = 0;
  for (int ci = 0; ci < sched.numContacts(); ++ci) {
    if (ci == lh) continue;
    three.push_back(sched.frameForces()[ci]);
    f3.segment<3>(k) = ocp.blocks(std::as_const(U)).f(1, ci);
    k += 3;
  }
  Data data(model);
  const VectorX a1 = ocp.blocks(std::as_const(U)).a(1);
  const VectorX u1 = rnea(model, data, ocp.q(1), ocp.v(1), a1, three, f3);
  EXPECT_LT((ocp.u(1) - u1).norm(), 1e-10 * (1.0 + u1.norm()));
  // Stage 0 still has all four.
  VectorX f4 = ocp.blocks(std::as_const(U)).f(0);
  const VectorX a0 = ocp.blocks(std::as_const(U)).a(0);
  const VectorX u0 = rnea(model, data, ocp.q(0), ocp.v(0), a0, sched.frameForces(), f4);
  EXPECT_LT((ocp.u(0) - u0).norm(), 1e-10 * (1.0 + u0.norm()));
}

TEST(ContactSchedule, NamedBlocksAddressTheLayout) {
  OcpCase c = makeOcpCase("odd");  // a surface contact and a user constraint
  const Model& model = *c.model;
  InverseDynamicsOcpSettings s;
  s.N = 4;
  s.contacts = c.contacts;
  InverseDynamicsOcp ocp(model, c.stage, c.terminal, s, c.constraints);
  const StageLayout& L = ocp.layout();
  VectorX U = VectorX::LinSpaced(ocp.dimU(), 0.0, ocp.dimU() - 1.0);
  IdBlocks<VectorX> b = ocp.blocks(U);
  EXPECT_EQ(b.a(2)[0], 2 * L.size + L.a);
  EXPECT_EQ(b.f(3, "tool_frame").size(), 6);
  EXPECT_EQ(b.f(3, 0)[5], 3 * L.size + L.f + 5);
  EXPECT_EQ(b.eta(1, 0)[0], 1 * L.size + L.eta);
  EXPECT_EQ(b.nu(0).size(), model.npassive());
  EXPECT_EQ(b.mu(3)[0], 3 * L.size + L.mu);
  b.a(1).setConstant(-1.0);
  EXPECT_EQ(U[L.size + L.a + model.nv - 1], -1.0);
  EXPECT_THROW(b.a(4), Error);
  EXPECT_THROW(b.f(0, 1), Error);
  EXPECT_THROW(b.f(0, "NO_SUCH_FRAME"), Error);
  VectorX wrong(3);
  EXPECT_THROW(ocp.blocks(wrong), Error);
}

TEST(ContactSchedule, BadInputsAreErrors) {
  OcpCase c = makeOcpCase("anymal");
  const Model& model = *c.model;
  ContactSchedule s(model, c.contacts, 5);
  EXPECT_THROW(s.setActive(5, 0, false), Error);
  EXPECT_THROW(s.setActive(0, 4, false), Error);
  EXPECT_THROW(s.setSurfaceReference(0, 0, SE3::Identity()), Error);  // a point contact
  EXPECT_THROW(s.setPointReference(0, 0, Vec3(NAN, 0, 0)), Error);
  std::vector<Contact> twice = {c.contacts[0], c.contacts[0]};
  EXPECT_THROW(ContactSchedule(model, twice, 5), Error);
  EXPECT_THROW(ContactSchedule(model, c.contacts, 0), Error);
}

}  // namespace
}  // namespace idmpc::test
