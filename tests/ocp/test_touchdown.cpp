// The touch-down constraint (docs/walking.md): a foot that lands at knot k + 1 arrives at rest,
// imposed by stage k on its own (q, v, a). Checked on ANYmal with one foot in the air for the
// first stages of a short horizon: the rows against finite differences of the foot velocity
// at the next knot, the linearisation against the problem (objective slope, the equalities'
// rate), the Riccati step against the dense KKT system, and the solved plan's foot velocity
// at the touch-down knot, computed from its state by a separate kinematics pass.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <utility>

#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/ocp/gait.hpp"
#include "idmpc/ocp/multiple_shooting.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"
#include "idmpc/solvers/newton_solver.hpp"
#include "support/finite_differences.hpp"
#include "support/random_state.hpp"
#include "support/shooting_checks.hpp"

namespace idmpc::test {
namespace {

constexpr int kN = 6, kLanding = 3;  // LF swings over stages 0 .. 2 and lands at knot 3

struct Case {
  Model model = loadModel("anymal");
  std::unique_ptr<InverseDynamicsOcp> ocp;
  VectorX x, U;
  double horizon = 0.12;
  int foot = 0;
};

// The twist's problem on a short horizon with LF lifted at the start: its knots move a little
// off the standing configuration, and the foot has a velocity to lose before it lands.
std::unique_ptr<Case> makeCase(bool touchdown, std::mt19937& rng) {
  auto c = std::make_unique<Case>();
  experiments::TwistSettings ts;
  ts.N = kN;
  ts.threads = 1;
  const VectorX q0 = experiments::twistStandingConfiguration(c->model, ts.base_height);
  experiments::TwistProblem tp = experiments::makeTwistProblem(c->model, ts, q0);
  c->ocp = std::move(tp.ocp);
  c->U = tp.U0;
  ContactSchedule& schedule = c->ocp->contactSchedule();
  c->foot = schedule.index("LF_FOOT");
  for (int i = 0; i < kLanding; ++i) schedule.setActive(i, c->foot, false);
  schedule.setTouchdownConstraints(touchdown);
  const int nv = c->model.nv;
  c->x.resize(c->model.nq + nv);
  c->x << integrate(c->model, q0, randomVector(nv, rng, 0.01)), randomVector(nv, rng, 0.2);
  return c;
}

ShootingIterate perturbedIterate(const Case& c, MultipleShootingProblem& ms, std::mt19937& rng) {
  ShootingIterate z = ms.createIterate();
  ms.iterateFromU(c.x, c.horizon, c.U, z);
  for (size_t i = 1; i < z.q.size(); ++i) {
    z.q[i] = integrate(c.model, z.q[i], randomVector(c.model.nv, rng, 0.01));
    z.v[i] += randomVector(c.model.nv, rng, 0.05);
  }
  for (size_t i = 0; i < z.a.size(); ++i) {
    z.a[i] += randomVector(c.model.nv, rng, 0.5);
    z.f[i] += randomVector(z.f[i].size(), rng, 2.0);
  }
  return z;
}

// The foot's world velocity at (q, v), from a pass of its own.
Vec3 footVelocity(const Model& model, const VectorX& q, const VectorX& v) {
  Data d(model);
  computeKinematicsWorld(model, d, q, v, VectorX::Zero(model.nv));
  return framePointVelocity(model, d, model.frameIndex("LF_FOOT"));
}

TEST(Touchdown, ScheduleMarksTheStageBeforeTheLanding) {
  std::mt19937 rng(1701);
  const auto c = makeCase(true, rng);
  const ContactSchedule& s = c->ocp->contactSchedule();
  for (int i = 0; i < kN; ++i) {
    for (int k = 0; k < s.numContacts(); ++k) EXPECT_EQ(s.touchdown(i, k), k == c->foot && i == kLanding - 1) << i << " " << k;
  }
  const auto off = makeCase(false, rng);
  for (int i = 0; i < kN; ++i) EXPECT_FALSE(off->ocp->contactSchedule().touchdown(i, off->foot));
}

// The rows of stage kLanding - 1 and their Jacobian in y = [dq, dv, da, df] against central
// differences of pdot(q (+) dtau v, v + dtau a) (forces: no effect on them).
TEST(Touchdown, RowsMatchFiniteDifferences) {
  std::mt19937 rng(1702);
  const auto c = makeCase(true, rng);
  const Model& model = c->model;
  const int nv = model.nv, nf = 12;
  const InverseDynamicsStage& stage = c->ocp->stage();
  const ContactSchedule& schedule = c->ocp->contactSchedule();
  const double dtau = c->horizon / kN;
  const int i = kLanding - 1;
  StageData d = stage.createData();
  StageWorkspace w = stage.createLinearizationWorkspace();
  StageLinearization lin = stage.createLinearization();
  const VectorX q = integrate(model, c->x.head(model.nq), randomVector(nv, rng, 0.05));
  const VectorX v = randomVector(nv, rng, 0.5);
  d.a = randomVector(nv, rng, 2.0);
  d.f = randomVector(nf, rng, 20.0);
  d.t = 0.0;
  const VectorX a = d.a;
  stage.linearize(schedule, i, q, v, w, d, lin, {}, dtau);
  const int r = stage.layout().nnu + schedule.offset(c->foot);

  auto rows = [&](const VectorX& qq, const VectorX& vv, const VectorX& aa) {
    return VectorX(footVelocity(model, integrate(model, qq, VectorX(dtau * vv)), vv + dtau * aa));
  };
  EXPECT_LT((lin.c.segment<3>(r) - rows(q, v, a)).norm(), 1e-12);
  const MatrixX Jq = fdConfiguration(model, q, [&](const VectorX& qq) { return rows(qq, v, a); });
  const MatrixX Jv = fdVector(v, [&](const VectorX& vv) { return rows(q, vv, a); });
  const MatrixX Ja = fdVector(a, [&](const VectorX& aa) { return rows(q, v, aa); });
  const MatrixX J = lin.Jc.middleRows(r, 3);
  EXPECT_LT((J.leftCols(nv) - Jq).norm(), 1e-6 * (1.0 + Jq.norm()));
  EXPECT_LT((J.middleCols(nv, nv) - Jv).norm(), 1e-6 * (1.0 + Jv.norm()));
  EXPECT_LT((J.middleCols(2 * nv, nv) - Ja).norm(), 1e-6 * (1.0 + Ja.norm()));
  EXPECT_EQ(J.rightCols(nf).norm(), 0.0);
  // The other rows are the standing feet's Baumgarte rows, unchanged by the flag.
  StageLinearization lin0 = stage.createLinearization();
  StageData d0 = stage.createData();
  d0.a = a;
  d0.f = d.f;
  ContactSchedule plain = schedule;
  plain.setTouchdownConstraints(false);
  stage.linearize(plain, i, q, v, w, d0, lin0, {}, dtau);
  EXPECT_EQ((lin.c.head(r) - lin0.c.head(r)).norm(), 0.0);
}

// The linearisation of the multiple-shooting problem with the touch-down: gradient, equality
// rate, Riccati against dense KKT (the checks of test_newton).
TEST(Touchdown, LinearisationAndRiccatiStep) {
  std::mt19937 rng(1703);
  const auto c = makeCase(true, rng);
  MultipleShootingProblem ms(*c->ocp);
  const ShootingIterate z = perturbedIterate(*c, ms, rng);
  LqProblem lq = ms.createLqProblem();
  const double J = ms.linearize(0.0, c->x, c->horizon, z, lq);
  const ShootingProblem::Evaluation e = ms.evaluate(0.0, c->x, c->horizon, z);
  EXPECT_NEAR(J, e.cost, 1e-12 * std::abs(J));
  expectObjectiveSlope(ms, 0.0, c->x, c->horizon, z, lq, rng);
  expectViolationRate(ms, 0.0, c->x, c->horizon, z, lq);
  expectRiccatiEqualsDenseKkt(ms, lq);
}

// Solved to a KKT point, the plan's foot is at rest at the touch-down knot and its force slot
// zero before it; without the constraint the same problem lands the foot moving.
TEST(Touchdown, SolvedPlanLandsAtRest) {
  double speed[2];
  for (const bool on : {true, false}) {
    std::mt19937 rng(1704);
    const auto c = makeCase(on, rng);
    MultipleShootingProblem ms(*c->ocp);
    ShootingIterate z = ms.createIterate();
    ms.iterateFromU(c->x, c->horizon, c->U, z);
    NewtonSolver solver(ms, NewtonSettings{});
    ASSERT_EQ(solver.solve(0.0, c->x, c->horizon, z), SolverStatus::Ok);
    speed[on ? 0 : 1] = footVelocity(c->model, z.q[kLanding], z.v[kLanding]).norm();
    if (on) {
      EXPECT_LT(z.f[kLanding - 1].segment<3>(3 * c->foot).norm(), 1e-9);
    }
  }
  std::printf("foot speed at the touch-down knot: %.3e m/s with the constraint, %.3e without\n", speed[0], speed[1]);
  EXPECT_LT(speed[0], 1e-8);
  EXPECT_GT(speed[1], 1e-3);
}

// The warm start after a shift (MultipleShootingProblem::warmStartSchedule): a slot the
// schedule makes active whose force is zero gets m g / n_active along z, its cone and normal
// force rows' slacks their values there and duals barrier / slack; every other variable is
// left as it was. At the next call, so does a slot that became active since the last one, and
// an active slot whose force is outside its cone.
TEST(Touchdown, WarmStartGivesALandingSlotALoad) {
  std::mt19937 rng(1705);
  const Model model = loadModel("anymal");
  experiments::TwistSettings ts;
  ts.N = kN;
  ts.threads = 1;
  ts.inequalities = true;
  const VectorX q0 = experiments::twistStandingConfiguration(model, ts.base_height);
  experiments::TwistProblem tp = experiments::makeTwistProblem(model, ts, q0);
  ContactSchedule& schedule = tp.ocp->contactSchedule();
  const int lf = schedule.index("LF_FOOT");
  for (int i = 0; i < kLanding; ++i) schedule.setActive(i, lf, false);
  const int rh = schedule.index("RH_FOOT");
  schedule.setActive(kN - 1, rh, false);  // RH lands at the last stage before the second call
  MultipleShootingProblem ms(*tp.ocp);
  ASSERT_GT(ms.ni(), 0);
  VectorX x(model.nq + model.nv);
  x << q0, VectorX::Zero(model.nv);
  ShootingIterate z = ms.createIterate();
  ms.iterateFromU(x, 0.12, tp.U0, z);
  for (int i = 0; i < kN; ++i) {
    z.slack[i] = VectorX::Constant(ms.ni(), 0.5);
    z.dual[i] = VectorX::Constant(ms.ni(), 0.002);
  }
  // Stage kLanding: LF's first stance stage, as a shifted plan leaves it (zero force); stage 0:
  // an inactive slot with a leftover force, which stays; the later stages: active slots with
  // a load.
  z.f[kLanding].segment<3>(3 * lf).setZero();
  z.f[0].segment<3>(3 * lf) = Vec3(1.0, -2.0, 3.0);
  const ShootingIterate before = z;
  ms.warmStartSchedule(z);
  const double share = model.totalMass() * -model.gravity.z() / 4.0;
  EXPECT_LT((z.f[kLanding].segment<3>(3 * lf) - Vec3(0.0, 0.0, share)).norm(), 1e-12);
  EXPECT_EQ(z.f[0].segment<3>(3 * lf), Vec3(1.0, -2.0, 3.0)) << "an inactive slot is the rows' business";
  for (int i = 0; i < kN; ++i) {
    for (int c = 0; c < 4; ++c) {
      if (c == lf && (i == kLanding || i == 0)) continue;
      EXPECT_EQ(z.f[i].segment<3>(3 * c), before.f[i].segment<3>(3 * c)) << i << " " << c;
    }
  }
  // The landing slot's rows: slack = its row's value (the cone rows mu f_z - |f_t| combinations
  // and f_z, all positive at a vertical load), duals barrier / slack; the other rows as they were.
  const StageInequalities& terms = tp.ocp->stage().inequalities();
  int r = 0, changed = 0;
  for (size_t k = 0; k < terms.terms().size(); ++k) {
    const int n = terms.terms()[k]->dim();
    for (int j = r; j < r + n; ++j) {
      for (int i = 0; i < kN; ++i) {
        if (i == kLanding && terms.termContact(k) == lf) {
          EXPECT_GT(z.slack[i][j], 1.0) << "a vertical load is well inside the cone";
          EXPECT_NEAR(z.slack[i][j] * z.dual[i][j], ms.barrier(), 1e-15);
          ++changed;
        } else {
          EXPECT_EQ(z.slack[i][j], 0.5);
          EXPECT_EQ(z.dual[i][j], 0.002);
        }
      }
    }
    r += n;
  }
  EXPECT_GT(changed, 0);
  // The values are the rows' own: the problem evaluated at the new forces gives them.
  ms.evaluate(0.0, x, 0.12, z);
  const VectorX& g = ms.inequalityValues(kLanding);
  r = 0;
  for (size_t k = 0; k < terms.terms().size(); ++k) {
    const int n = terms.terms()[k]->dim();
    if (terms.termContact(k) == lf) {
      EXPECT_LT((z.slack[kLanding].segment(r, n) - g.segment(r, n)).norm(), 1e-9);
    }
    r += n;
  }

  // The next update. LF's landing has moved one stage earlier, into a slot whose force is a
  // pinning's leftover (not zero, and on the cone's edge); RH lands at the last stage with a
  // force well inside its cone; a shift has left RF's force at stage kLanding + 1 outside its
  // cone, and LH's at stage 1 inside but within sqrt(barrier) of a face. LF's and RF's slots
  // get the load, with their rows' slacks and duals; RH's (landed, inside), LH's (not landed)
  // and every other slot keep their forces.
  const int rf = schedule.index("RF_FOOT"), lh = schedule.index("LH_FOOT");
  const double mu = 0.6 / std::sqrt(2.0);  // the 4-face pyramid's |f_x| bound per unit f_z
  schedule.setActive(kLanding - 1, lf, true);
  schedule.setActive(kN - 1, rh, true);
  z.f[kLanding - 1].segment<3>(3 * lf) = Vec3(0.0, 4e-4, 1e-3);
  z.f[kN - 1].segment<3>(3 * rh) = Vec3(1.0, -1.0, 50.0);
  z.f[kLanding + 1].segment<3>(3 * rf) = Vec3(50.0, 0.0, 10.0);  // |f_x| > mu f_z / sqrt 2
  z.f[1].segment<3>(3 * lh) = Vec3(mu * 10.0 - 0.01, 0.0, 10.0);  // 0.01 inside a face
  ASSERT_LT(0.01, std::sqrt(ms.barrier()));
  const ShootingIterate second = z;
  ms.warmStartSchedule(z);
  EXPECT_LT((z.f[kLanding - 1].segment<3>(3 * lf) - Vec3(0.0, 0.0, share)).norm(), 1e-12) << "landed";
  EXPECT_LT((z.f[kLanding + 1].segment<3>(3 * rf) - Vec3(0.0, 0.0, share)).norm(), 1e-12) << "outside";
  for (int i = 0; i < kN; ++i) {
    for (int c = 0; c < 4; ++c) {
      if ((c == lf && i == kLanding - 1) || (c == rf && i == kLanding + 1)) continue;
      EXPECT_EQ(z.f[i].segment<3>(3 * c), second.f[i].segment<3>(3 * c)) << i << " " << c;
    }
  }
  r = 0;
  for (size_t k = 0; k < terms.terms().size(); ++k) {
    const int n = terms.terms()[k]->dim(), c = terms.termContact(k);
    for (int j = r; j < r + n; ++j) {
      for (const auto& [i, reset] : {std::pair{kLanding - 1, lf}, std::pair{kLanding + 1, rf}}) {
        if (c != reset) continue;
        EXPECT_GT(z.slack[i][j], 1.0) << i << " " << j;
        EXPECT_NEAR(z.slack[i][j] * z.dual[i][j], ms.barrier(), 1e-15);
      }
    }
    r += n;
  }
}

}  // namespace
}  // namespace idmpc::test
