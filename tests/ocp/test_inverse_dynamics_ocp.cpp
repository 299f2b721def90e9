// The optimality conditions of the inverse-dynamics formulation against the cost they come
// from (docs/optimality_conditions.md, gradient test), and its other properties.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "idmpc/error.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "ocp/ocp_fixtures.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

struct GradientCase {
  std::string name;
  DerivativeMode mode;
};

void PrintTo(const GradientCase& c, std::ostream* os) {
  *os << c.name << (c.mode == DerivativeMode::VectorJacobian ? " (vjp)" : " (matrix)");
}

class IdGradientTest : public ::testing::TestWithParam<GradientCase> {};

TEST_P(IdGradientTest, ResidualRowsAreGradientsOfTheAugmentedCost) {
  OcpCase c = makeOcpCase(GetParam().name);
  const Model& model = *c.model;
  InverseDynamicsOcpSettings s;
  s.N = 6;
  s.contacts = c.contacts;
  s.baumgarte = {20.0, 400.0};
  s.derivatives = GetParam().mode;
  InverseDynamicsOcp ocp(model, c.stage, c.terminal, s, c.constraints);
  const StageLayout& L = ocp.layout();
  std::mt19937 rng(41);
  for (int trial = 0; trial < 3; ++trial) {
    const State st = randomState(model, rng, 0.5);
    VectorX x(ocp.dimX());
    x << (GetParam().name == "anymal" ? anymalStanding(model) : st.q), st.v;
    VectorX U = randomVector(ocp.dimU(), rng);
    for (int i = 0; i < s.N; ++i) U.segment(i * L.size + L.f, L.nf) *= 50.0;  // forces ~ weight
    const double t = 0.7, T = 0.6, dtau = T / s.N;
    VectorX F;
    ocp.residual(t, x, T, U, F);
    const double eps = 1e-6;
    double worst = 0.0;
    for (int i = 0; i < s.N; ++i) {
      for (int blk = 0; blk < 2; ++blk) {
        const int off = i * L.size + (blk == 0 ? L.a : L.f);
        const int n = blk == 0 ? L.na : L.nf;
        for (int k = 0; k < n; ++k) {
          VectorX Up = U, Um = U;
          Up[off + k] += eps;
          Um[off + k] -= eps;
          const double fd = (ocp.augmentedCost(t, x, T, Up) - ocp.augmentedCost(t, x, T, Um)) / (2 * eps);
          const double an = dtau * F[off + k];
          worst = std::max(worst, std::abs(fd - an) / std::max(1.0, std::abs(fd)));
          ASSERT_LT(std::abs(fd - an), 1e-6 * std::max(1.0, std::abs(fd)))
              << "stage " << i << (blk == 0 ? " a" : " f") << "[" << k << "]: fd " << fd
              << " vs dtau*F " << an;
        }
      }
    }
    RecordProperty("worst_relative_error", std::to_string(worst));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, IdGradientTest,
    ::testing::Values(GradientCase{"arm", DerivativeMode::VectorJacobian},
                      GradientCase{"chain16p4", DerivativeMode::VectorJacobian},
                      GradientCase{"anymal", DerivativeMode::VectorJacobian},
                      GradientCase{"odd", DerivativeMode::VectorJacobian},
                      GradientCase{"arm", DerivativeMode::FullMatrix},
                      GradientCase{"chain16p4", DerivativeMode::FullMatrix},
                      GradientCase{"anymal", DerivativeMode::FullMatrix},
                      GradientCase{"odd", DerivativeMode::FullMatrix}),
    [](const auto& info) {
      return info.param.name +
             (info.param.mode == DerivativeMode::VectorJacobian ? "_vjp" : "_matrix");
    });

// C/GMRES's relaxed barrier (docs/inequalities.md, "C/GMRES: relaxed barrier") in the
// gradient test: the arm with torque limits (through RNEA: the barrier's u block reaches the
// rows through beta (29)) and velocity limits, and ANYmal with torque limits, a pyramid and a
// smooth friction cone and unilateral normal forces, one foot lifted at two stages (its rows
// read g = 1). The random points put rows on both sides of delta and some below zero, so both
// pieces of the barrier are differentiated; and the barrier changes the rows.
TEST(InverseDynamicsOcp, RelaxedBarrierKeepsTheGradientTest) {
  for (const char* name : {"arm", "anymal"}) {
    for (DerivativeMode mode : {DerivativeMode::VectorJacobian, DerivativeMode::FullMatrix}) {
      OcpCase c = makeOcpCase(name);
      const Model& model = *c.model;
      const bool anymal = std::string(name) == "anymal";
      InequalityConstraints terms;
      if (anymal) {
        terms.push_back(std::make_shared<TorqueLimits>(model, 30.0));
        for (const Contact& ct : c.contacts) {
          const FrictionConeForm form = ct.frame == "LF_FOOT" ? FrictionConeForm::Smooth : FrictionConeForm::Pyramid;
          terms.push_back(std::make_shared<FrictionCone>(c.contacts, ct.frame, 0.6, form));
          terms.push_back(std::make_shared<UnilateralContactForce>(c.contacts, ct.frame));
        }
      } else {
        terms.push_back(std::make_shared<TorqueLimits>(model, 3.0));
        terms.push_back(std::make_shared<JointVelocityLimits>(model));
      }
      InverseDynamicsOcpSettings s;
      s.N = 6;
      s.contacts = c.contacts;
      s.baumgarte = {20.0, 400.0};
      s.derivatives = mode;
      s.barrier = {0.05, 2.0};
      InverseDynamicsOcp ocp(model, c.stage, c.terminal, s, c.constraints, terms);
      InverseDynamicsOcp plain(model, c.stage, c.terminal, s, c.constraints);
      if (anymal) {
        for (InverseDynamicsOcp* o : {&ocp, &plain}) {
          o->contactSchedule().setActive(2, 1, false);
          o->contactSchedule().setActive(3, 1, false);
        }
      }
      const StageLayout& L = ocp.layout();
      std::mt19937 rng(44);
      int below_zero = 0, below_delta = 0, above_delta = 0;
      for (int trial = 0; trial < 2; ++trial) {
        const State st = randomState(model, rng, 0.5);
        VectorX x(ocp.dimX());
        x << (anymal ? anymalStanding(model) : st.q), st.v;
        VectorX U = randomVector(ocp.dimU(), rng);
        for (int i = 0; i < s.N; ++i) {
          U.segment(i * L.size + L.f, L.nf) *= 50.0;
          // Forces near the standing ones, so that most cones hold and some do not.
          for (int k = 0; k < L.nf / 3; ++k) U[i * L.size + L.f + 3 * k + 2] += 100.0;
        }
        const double t = 0.7, T = 0.6;
        VectorX F, F_plain;
        ocp.residual(t, x, T, U, F);
        plain.residual(t, x, T, U, F_plain);
        EXPECT_GT((F - F_plain).norm(), 1e-6 * F_plain.norm()) << name;
        for (int i = 0; i < s.N; ++i) {
          for (double g : ocp.stageData(i).ineq) {
            below_zero += g < 0.0;
            below_delta += g >= 0.0 && g < s.barrier.delta;
            above_delta += g >= s.barrier.delta;
          }
        }
        expectRowsAreCostGradient(ocp, t, x, T, s.N, U, F, 1, name);
      }
      EXPECT_GT(below_zero, 0) << name;
      EXPECT_GT(below_delta, 0) << name;
      EXPECT_GT(above_delta, 0) << name;
    }
  }
}

// The relaxed barrier: C2 at delta, -log g above it, finite with a finite slope for g <= 0,
// and bad parameters are errors that name them.
TEST(RelaxedBarrier, IsTwiceDifferentiableAndChecksItsParameters) {
  const RelaxedBarrier b{0.3, 0.5};
  EXPECT_NEAR(b.value(2.0), -0.3 * std::log(2.0), 1e-15);
  for (double g : {-1.0, 0.0, 0.2, 0.49, 0.5, 0.51, 3.0}) {
    const double e = 1e-6;
    EXPECT_NEAR((b.value(g + e) - b.value(g - e)) / (2 * e), b.derivative(g), 1e-8) << g;
    // B''' jumps at delta: there the central difference is first-order accurate.
    EXPECT_NEAR((b.derivative(g + e) - b.derivative(g - e)) / (2 * e), b.curvature(g), 1e-5) << g;
  }
  const double d = b.delta, e = 1e-12;
  EXPECT_NEAR(b.value(d - e), b.value(d), 1e-10);
  EXPECT_NEAR(b.derivative(d - e), b.derivative(d), 1e-10);
  EXPECT_NEAR(b.curvature(d - e), b.curvature(d), 1e-9);
  EXPECT_TRUE(std::isfinite(b.value(-100.0)) && std::isfinite(b.derivative(-100.0)));
  OcpCase c = makeOcpCase("arm");
  auto expectError = [&](RelaxedBarrier bad, const std::string& names) {
    InverseDynamicsOcpSettings s;
    s.barrier = bad;
    try {
      InverseDynamicsOcp ocp(*c.model, c.stage, c.terminal, s);
      ADD_FAILURE() << "no error for " << names;
    } catch (const Error& err) {
      EXPECT_NE(std::string(err.what()).find(names), std::string::npos) << err.what();
    }
  };
  expectError({0.0, 1.0}, "barrier.weight");
  expectError({-1.0, 1.0}, "barrier.weight");
  expectError({std::nan(""), 1.0}, "barrier.weight");
  expectError({1.0, 0.0}, "barrier.delta");
  expectError({1.0, std::numeric_limits<double>::infinity()}, "barrier.delta");
}

// The terminal ramp (docs/optimality_conditions.md): with T below the ramp the terminal cost
// is weighted by T / ramp in the cost and in the rows alike (the gradient test holds), and
// the rows differ from the unramped problem's; at T above the ramp nothing changes.
TEST(InverseDynamicsOcp, TerminalRampWeighsCostAndRowsAlike) {
  for (const char* name : {"arm", "anymal"}) {
    OcpCase c = makeOcpCase(name);
    const Model& model = *c.model;
    InverseDynamicsOcpSettings s;
    s.N = 5;
    s.contacts = c.contacts;
    s.baumgarte = {20.0, 400.0};
    InverseDynamicsOcp plain(model, c.stage, c.terminal, s, c.constraints);
    s.terminal_ramp = 1.5;
    InverseDynamicsOcp ramped(model, c.stage, c.terminal, s, c.constraints);
    std::mt19937 rng(43);
    const State st = randomState(model, rng, 0.5);
    VectorX x(ramped.dimX());
    x << (std::string(name) == "anymal" ? anymalStanding(model) : st.q), st.v;
    VectorX U = randomVector(ramped.dimU(), rng);
    const double t = 0.2, T = 0.6;
    VectorX F, F_plain;
    ramped.residual(t, x, T, U, F);
    plain.residual(t, x, T, U, F_plain);
    EXPECT_GT((F - F_plain).norm(), 1e-6 * F_plain.norm()) << name;
    expectRowsAreCostGradient(ramped, t, x, T, s.N, U, F, 7, name);
    ramped.residual(t, x, 2.0, U, F);
    plain.residual(t, x, 2.0, U, F_plain);
    EXPECT_EQ(F, F_plain) << name;
  }
  InverseDynamicsOcpSettings bad;
  bad.terminal_ramp = -1.0;
  OcpCase c = makeOcpCase("arm");
  EXPECT_THROW(InverseDynamicsOcp(*c.model, c.stage, c.terminal, bad), Error);
}

// A known disturbance d: the torques become ID - d everywhere (eq. (33) and the rows), and
// the rows stay the gradient of the augmented cost.
TEST(InverseDynamicsOcp, DisturbanceShiftsEveryTorqueAndKeepsTheGradientTest) {
  OcpCase c = makeOcpCase("anymal");
  const Model& model = *c.model;
  InverseDynamicsOcpSettings s;
  s.N = 4;
  s.contacts = c.contacts;
  InverseDynamicsOcp ocp(model, c.stage, c.terminal, s, c.constraints);
  std::mt19937 rng(47);
  VectorX x(ocp.dimX());
  x << anymalStanding(model), randomVector(model.nv, rng, 0.1);
  VectorX U = randomVector(ocp.dimU(), rng);
  const VectorX d = randomVector(model.nv, rng, 20.0);
  const VectorX tau0 = ocp.appliedTorque(x, U);
  VectorX F0;
  ocp.residual(0.1, x, 0.4, U, F0);
  ocp.setDisturbance(d);
  VectorX expected = tau0 - d;
  for (int k : model.passive_dofs) expected[k] = 0.0;
  EXPECT_LT((ocp.appliedTorque(x, U) - expected).norm(), 1e-12 * expected.norm());
  VectorX F;
  ocp.residual(0.1, x, 0.4, U, F);
  EXPECT_GT((F - F0).norm(), 1e-3);
  expectRowsAreCostGradient(ocp, 0.1, x, 0.4, s.N, U, F, 5, "with d");
  EXPECT_THROW(ocp.setDisturbance(VectorX::Zero(3)), Error);
}

TEST(InverseDynamicsOcp, VjpAndMatrixPathsAgree) {
  for (const char* name : {"arm", "anymal", "odd"}) {
    OcpCase c = makeOcpCase(name);
    InverseDynamicsOcpSettings s;
    s.N = 8;
    s.contacts = c.contacts;
    s.baumgarte = {20.0, 400.0};
    InverseDynamicsOcp vjp(*c.model, c.stage, c.terminal, s, c.constraints);
    s.derivatives = DerivativeMode::FullMatrix;
    InverseDynamicsOcp mat(*c.model, c.stage, c.terminal, s, c.constraints);
    std::mt19937 rng(42);
    const State st = randomState(*c.model, rng, 0.5);
    VectorX x(vjp.dimX());
    x << st.q, st.v;
    const VectorX U = randomVector(vjp.dimU(), rng);
    VectorX F1, F2;
    vjp.residual(0.1, x, 0.5, U, F1);
    mat.residual(0.1, x, 0.5, U, F2);
    EXPECT_LT((F1 - F2).norm(), 1e-9 * (1.0 + F2.norm())) << name;
  }
}

TEST(InverseDynamicsOcp, ThreadedResidualEqualsSerial) {
  for (const char* name : {"anymal", "chain16p4"}) {
    OcpCase c = makeOcpCase(name);
    InverseDynamicsOcpSettings s;
    s.N = 9;
    s.contacts = c.contacts;
    s.baumgarte = {20.0, 400.0};
    InverseDynamicsOcp serial(*c.model, c.stage, c.terminal, s);
    s.threads = 2;
    InverseDynamicsOcp threaded(*c.model, c.stage, c.terminal, s);
    EXPECT_EQ(threaded.threads(), 2);
    std::mt19937 rng(45);
    const State st = randomState(*c.model, rng, 0.5);
    VectorX x(serial.dimX());
    x << st.q, st.v;
    for (int k = 0; k < 20; ++k) {
      const VectorX U = randomVector(serial.dimU(), rng);
      VectorX F1, F2;
      serial.residual(0.1, x, 0.5, U, F1);
      threaded.residual(0.1, x, 0.5, U, F2);
      ASSERT_EQ(F1, F2) << name;  // the same operations in the same order per stage
    }
  }
}

// Psi vanishes along a motion that keeps the feet still: ANYmal standing still at the
// reference with its feet as the contact references.
TEST(InverseDynamicsOcp, BaumgarteResidualVanishesWhenFeetStayStill) {
  OcpCase c = makeOcpCase("anymal");
  const Model& model = *c.model;
  const VectorX q0 = anymalStanding(model);
  Data data(model);
  forwardKinematics(model, data, q0);
  updateFramePlacements(model, data);
  for (Contact& ct : c.contacts) ct.p_ref = data.oMf[model.frameIndex(ct.frame)].p;
  InverseDynamicsOcpSettings s;
  s.N = 10;
  s.contacts = c.contacts;
  s.baumgarte = {20.0, 400.0};
  InverseDynamicsOcp ocp(model, c.stage, c.terminal, s);
  VectorX x(ocp.dimX());
  x << q0, VectorX::Zero(model.nv);
  std::mt19937 rng(43);
  VectorX U = randomVector(ocp.dimU(), rng);
  for (int i = 0; i < s.N; ++i) U.segment(i * ocp.layout().size, model.nv).setZero();  // a = 0
  VectorX F;
  ocp.residual(0.0, x, 0.5, U, F);
  EXPECT_LT(ocp.residualNorms(F).baumgarte, 1e-12);
  EXPECT_LT(ocp.maxContactError(), 1e-12);
  // ... and does not when a foot's reference moves.
  s.contacts[0].p_ref.x() += 0.01;
  InverseDynamicsOcp moved(model, c.stage, c.terminal, s);
  moved.residual(0.0, x, 0.5, U, F);
  EXPECT_NEAR(moved.maxContactError(), 0.01, 1e-12);
  EXPECT_GT(moved.residualNorms(F).baumgarte, 1.0);
}

// Rows (20) are Psi = psi_a + k_v psi_v + k_q psi (docs/conventions.md, Baumgarte) with psi, psi_v and
// psi_a all nonzero, against an independent computation: along the curve
// c(s) = p(q_i (+) (s v_i + s^2 / 2 a_i)), which agrees with the motion of stage i (constant
// acceleration a_i from (q_i, v_i)) to second order in s, psi = c(0) - p_ref and psi_v, psi_a
// are the first and second derivatives of c at 0, taken by five-point differences of the
// foot positions of forward kinematics. The rollout is recomputed here too (eqs. 31-32).
// Several gain pairs: a wrong gain or a swapped term fails.
TEST(InverseDynamicsOcp, BaumgarteResidualIsPsiAPlusKvPsiVPlusKqPsi) {
  OcpCase c = makeOcpCase("anymal");
  const Model& model = *c.model;
  std::mt19937 rng(46);
  VectorX q0 = integrate(model, anymalStanding(model), randomVector(model.nv, rng, 0.1));
  Data data(model);
  auto footPosition = [&](const VectorX& q, int frame) {
    forwardKinematics(model, data, q);
    updateFramePlacements(model, data);
    return Vec3(data.oMf[frame].p);
  };
  // The references: the feet at q0, moved by a few centimetres, so psi is not zero.
  for (Contact& ct : c.contacts) {
    ct.p_ref = footPosition(q0, model.frameIndex(ct.frame)) + randomVector(3, rng, 0.05);
  }
  const std::pair<double, double> gains[] = {{20.0, 400.0}, {3.0, 0.0}, {0.0, 50.0}, {7.0, 2.0}};
  for (const auto& [kv, kq] : gains) {
    InverseDynamicsOcpSettings s;
    s.N = 5;
    s.contacts = c.contacts;
    s.baumgarte = {kv, kq};
    InverseDynamicsOcp ocp(model, c.stage, c.terminal, s);
    const StageLayout& L = ocp.layout();
    VectorX x(ocp.dimX());
    x << q0, randomVector(model.nv, rng, 0.5);
    const VectorX U = randomVector(ocp.dimU(), rng);
    const double T = 0.4, dtau = T / s.N;
    VectorX F;
    ocp.residual(0.2, x, T, U, F);
    VectorX q = x.head(model.nq), v = x.tail(model.nv);
    for (int i = 0; i < s.N; ++i) {
      const VectorX a = U.segment(i * L.size + L.a, L.na);
      auto curve = [&](double sv, int frame) {
        return footPosition(integrate(model, q, sv * v + 0.5 * sv * sv * a), frame);
      };
      const double e = 1e-3;
      for (size_t k = 0; k < c.contacts.size(); ++k) {
        const int frame = model.frameIndex(c.contacts[k].frame);
        const Vec3 c0 = curve(0.0, frame), cp = curve(e, frame), cm = curve(-e, frame);
        const Vec3 cpp = curve(2 * e, frame), cmm = curve(-2 * e, frame);
        const Vec3 psi = c0 - c.contacts[k].p_ref;
        const Vec3 psi_v = (8.0 * (cp - cm) - (cpp - cmm)) / (12.0 * e);
        const Vec3 psi_a = (-cpp + 16.0 * cp - 30.0 * c0 + 16.0 * cm - cmm) / (12.0 * e * e);
        ASSERT_GT(psi.norm(), 1e-2);
        ASSERT_GT(psi_v.norm(), 1e-2);
        ASSERT_GT(psi_a.norm(), 1e-2);
        const Vec3 expected = psi_a + kv * psi_v + kq * psi;
        const Vec3 row = F.segment<3>(i * L.size + L.eta + 3 * static_cast<int>(k));
        EXPECT_LT((row - expected).norm(), 1e-6 * (1.0 + expected.norm()))
            << "k_v " << kv << ", k_q " << kq << ", stage " << i << ", " << c.contacts[k].frame
            << ": Psi " << row.transpose() << ", expected " << expected.transpose();
        EXPECT_LT((ocp.contactError(i).segment<3>(3 * k) - psi).norm(), 1e-12);
      }
      // The next knot (31)-(32).
      q = integrate(model, q, dtau * v);
      v += dtau * a;
      EXPECT_LT(difference(model, ocp.q(i + 1), q).norm(), 1e-12);
    }
  }
}

// Eq. (33) gives back the torque that produced a simulated motion.
TEST(InverseDynamicsOcp, TorqueOfEq33ReproducesASimulatedMotion) {
  OcpCase c = makeOcpCase("arm");
  const Model& model = *c.model;
  InverseDynamicsOcpSettings s;
  s.N = 5;
  InverseDynamicsOcp ocp(model, c.stage, c.terminal, s);
  Data data(model);
  std::mt19937 rng(44);
  for (int k = 0; k < 20; ++k) {
    const State st = randomState(model, rng);
    const VectorX a = aba(model, data, st.q, st.v, st.tau);  // the motion tau produces
    VectorX U = VectorX::Zero(ocp.dimU());
    U.head(model.nv) = a;
    const VectorX u = ocp.torque(st.q, st.v, U);
    EXPECT_LT((u - st.tau).norm(), 1e-9 * (1.0 + st.tau.norm()));
  }
}

TEST(InverseDynamicsOcp, BadInputsAreErrors) {
  OcpCase c = makeOcpCase("anymal");
  const Model& model = *c.model;
  InverseDynamicsOcpSettings s;
  s.N = 4;
  s.contacts = c.contacts;
  s.contacts[1].frame = "NO_SUCH_FOOT";
  try {
    InverseDynamicsOcp bad(model, c.stage, c.terminal, s);
    FAIL() << "unknown frame accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("NO_SUCH_FOOT"), std::string::npos) << e.what();
  }
  s.contacts = c.contacts;
  s.N = 0;
  EXPECT_THROW(InverseDynamicsOcp(model, c.stage, c.terminal, s), Error);
  s.N = 4;
  s.baumgarte.k_v = -1.0;
  EXPECT_THROW(InverseDynamicsOcp(model, c.stage, c.terminal, s), Error);
  s.baumgarte.k_v = 20.0;
  // A terminal cost that reads controls, and a weight of the wrong size.
  CostSum terminal = c.terminal;
  terminal.add("a", std::make_shared<VariableResidual>(KnotVariable::Acceleration, model.nv), Weight::scaledIdentity(model.nv, 1.0));
  EXPECT_THROW(InverseDynamicsOcp(model, c.stage, terminal, s), Error);
  CostSum stage = c.stage;
  stage.add("u2", std::make_shared<VariableResidual>(KnotVariable::Torque, 12), Weight::scaledIdentity(12, 1.0));
  try {
    InverseDynamicsOcp bad(model, stage, c.terminal, s);
    FAIL() << "wrong torque weight size accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("torque"), std::string::npos) << e.what();
  }
  InverseDynamicsOcp ocp(model, c.stage, c.terminal, s);
  VectorX x(ocp.dimX());
  x << anymalStanding(model), VectorX::Zero(model.nv);
  VectorX U = VectorX::Zero(ocp.dimU());
  EXPECT_THROW(ocp.checkInputs(x, VectorX::Zero(ocp.dimU() - 1)), Error);
  U[3] = std::numeric_limits<double>::quiet_NaN();
  try {
    ocp.checkInputs(x, U);
    FAIL() << "NaN accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("entry 3"), std::string::npos) << e.what();
  }
  // Every evaluation refuses wrong sizes (a NaN is the solver's to report, not an error).
  const VectorX short_U = VectorX::Zero(ocp.dimU() - 1), short_x = VectorX::Zero(ocp.dimX() - 1);
  VectorX F, x_next;
  EXPECT_THROW(ocp.residual(0.0, x, 0.5, short_U, F), Error);
  EXPECT_THROW(ocp.residual(0.0, short_x, 0.5, U, F), Error);
  EXPECT_THROW(ocp.augmentedCost(0.0, x, 0.5, short_U), Error);
  EXPECT_THROW(ocp.predictState(short_x, U, 1e-3, x_next), Error);
  EXPECT_THROW(ocp.appliedTorque(x, short_U), Error);
  EXPECT_THROW(ocp.torque(x.head(model.nq - 1), x.tail(model.nv), U), Error);
  EXPECT_NO_THROW(ocp.residual(0.0, x, 0.5, U, F));
}

}  // namespace
}  // namespace idmpc::test
