// Gaits as contact schedules (docs/walking.md): the phases of the standard gaits, the horizon
// a GaitPlan fills, and the swing curve's ends, apex and velocity.

#include <gtest/gtest.h>

#include <cmath>

#include "idmpc/error.hpp"
#include "idmpc/ocp/gait.hpp"
#include "idmpc/rbd/builders.hpp"

namespace idmpc::test {
namespace {

constexpr int LF = 0, LH = 1, RF = 2, RH = 3;

// The number of feet in stance at t, counted from the gait's definition by hand: foot c's
// phase (t - t_start) / period + offset_c, stance on [0, duty) of each cycle.
int stanceByHand(const Gait& g, int c, double t) {
  if (t < g.t_start) return 1;
  const double phi = (t - g.t_start) / g.period + g.offsets[static_cast<size_t>(c)];
  return phi - std::floor(phi) < g.duty ? 1 : 0;
}

TEST(Gait, StandardGaitsHaveTheirPairsAndSequences) {
  const double t0 = 0.5;
  const Gait trot = Gait::standard(GaitKind::Trot, t0);
  const Gait pace = Gait::standard(GaitKind::Pace, t0);
  const Gait crawl = Gait::standard(GaitKind::Crawl, t0);
  for (double t = 0.0; t < 3.0; t += 0.0037) {
    // Diagonal pairs move together in a trot, lateral pairs in a pace.
    EXPECT_EQ(trot.stance(LF, t), trot.stance(RH, t)) << t;
    EXPECT_EQ(trot.stance(LH, t), trot.stance(RF, t)) << t;
    EXPECT_EQ(pace.stance(LF, t), pace.stance(LH, t)) << t;
    EXPECT_EQ(pace.stance(RF, t), pace.stance(RH, t)) << t;
    int down = 0;
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(trot.stance(c, t) ? 1 : 0, stanceByHand(trot, c, t)) << t;
      EXPECT_EQ(crawl.stance(c, t) ? 1 : 0, stanceByHand(crawl, c, t)) << t;
      down += crawl.stance(c, t) ? 1 : 0;
    }
    EXPECT_GE(down, 3) << "a crawl keeps three feet down, t = " << t;
    if (t < t0) {
      for (int c = 0; c < 4; ++c) EXPECT_TRUE(trot.stance(c, t));
    }
  }
  // Each foot's cycle: lift-off at duty, landing at the cycle's end, as the phases say.
  for (int c = 0; c < 4; ++c) {
    for (int n = 0; n < 3; ++n) {
      const double lo = trot.liftoff(c, n), td = trot.touchdown(c, n);
      EXPECT_NEAR(td - lo, trot.swingDuration(), 1e-12);
      if (lo < t0) continue;
      EXPECT_TRUE(trot.stance(c, lo - 1e-9));
      EXPECT_FALSE(trot.stance(c, lo + 1e-9));
      EXPECT_FALSE(trot.stance(c, td - 1e-9));
      EXPECT_TRUE(trot.stance(c, td + 1e-9));
      EXPECT_EQ(trot.cycle(c, td + 1e-9), n + 1);
    }
  }
  const Gait stand = Gait::standard(GaitKind::Stand, t0);
  for (double t = 0.0; t < 3.0; t += 0.01) {
    EXPECT_TRUE(stand.stance(RF, t));
    EXPECT_EQ(stand.cycle(RF, t), 0) << "one endless stance";
  }
  EXPECT_THROW(Gait::standard(GaitKind::Trot, t0, 0.5, 1.5), Error);
  EXPECT_THROW(parseGaitKind("gallop"), Error);
  EXPECT_EQ(parseGaitKind("crawl"), GaitKind::Crawl);
}

std::vector<Vec3> standingFeet() {
  return {Vec3(0.3, 0.2, 0.03), Vec3(-0.3, 0.2, 0.03), Vec3(0.3, -0.2, 0.03), Vec3(-0.3, -0.2, 0.03)};
}

// The swing curve leaves the foothold and reaches the next one at rest, at the apex height in
// the middle, and its velocity is the derivative of its position.
TEST(Gait, SwingCurveEndsAtRestAndPeaksAtTheApex) {
  const Gait trot = Gait::standard(GaitKind::Trot, 0.0);
  GaitPlan plan(trot, standingFeet(), 0.02, 0.08);
  const Vec3 next(0.45, 0.25, 0.5);  // the height is the ground's
  plan.setNextFoothold(LF, next);
  const double lo = trot.liftoff(LF, 0), td = trot.touchdown(LF, 0);
  Vec3 p, v;
  plan.footReference(LF, lo - 1e-3, p, &v);
  EXPECT_LT((p - Vec3(0.3, 0.2, 0.02)).norm(), 1e-15);
  plan.footReference(LF, lo + 1e-9, p, &v);
  EXPECT_LT((p - Vec3(0.3, 0.2, 0.02)).norm(), 1e-6);
  EXPECT_LT(v.norm(), 1e-6);
  // The apex at 2/5 of the swing, the highest point; the horizontal motion done at 4/5.
  plan.footReference(LF, lo + 0.4 * (td - lo), p, &v);
  EXPECT_NEAR(p.z(), 0.02 + 0.08, 1e-12);
  EXPECT_NEAR(v.z(), 0.0, 1e-9);
  for (double s = 0.0; s <= 1.0; s += 0.01) {
    Vec3 ps;
    plan.footReference(LF, lo + s * (td - lo), ps);
    EXPECT_LE(ps.z(), 0.02 + 0.08 + 1e-12);
    EXPECT_GE(ps.z(), 0.02 - 1e-12);
    if (s >= 0.8) {
      EXPECT_LT((ps.head<2>() - next.head<2>()).norm(), 1e-12) << s;
    }
  }
  plan.footReference(LF, lo + 0.95 * (td - lo), p, &v);
  EXPECT_LT(std::abs(v.z()), 0.1) << "a slow descent at the end";
  plan.footReference(LF, td - 1e-9, p, &v);
  EXPECT_LT((p - Vec3(0.45, 0.25, 0.02)).norm(), 1e-6);
  EXPECT_LT(v.norm(), 1e-6);
  for (double t = lo + 0.01; t < td - 0.01; t += 0.013) {
    Vec3 pp, pm;
    plan.footReference(LF, t, p, &v);
    plan.footReference(LF, t + 1e-6, pp);
    plan.footReference(LF, t - 1e-6, pm);
    EXPECT_LT((v - (pp - pm) / 2e-6).norm(), 1e-6 * (1.0 + v.norm())) << t;
  }
  // A standing gait's feet stay on their footholds whatever the next ones are.
  GaitPlan standing(Gait::standard(GaitKind::Stand, 0.0), standingFeet(), 0.02, 0.08);
  standing.setNextFoothold(LF, next);
  standing.footReference(LF, 5.0, p);
  EXPECT_LT((p - Vec3(0.3, 0.2, 0.02)).norm(), 1e-15);
  // Landed in cycle 1, the foot stands on the new foothold.
  plan.footReference(LF, td + 1e-3, p);
  EXPECT_LT((p - Vec3(0.45, 0.25, 0.02)).norm(), 1e-15);
  plan.land(LF, 1, Vec3(0.44, 0.26, 0.07));
  plan.footReference(LF, td + 1e-3, p);
  EXPECT_LT((p - Vec3(0.44, 0.26, 0.02)).norm(), 1e-15);
}

// fill gives every stage the gait's stance feet at its own time, their references, and the
// touch-down stages (inactive, then active at the next stage).
TEST(Gait, FillsTheHorizon) {
  const Model model = loadModel("anymal");
  std::vector<Contact> contacts;
  for (const char* foot : {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"}) contacts.push_back({foot});
  const int N = 30;
  ContactSchedule schedule(model, contacts, N);
  const Gait trot = Gait::standard(GaitKind::Trot, 0.1);
  GaitPlan plan(trot, standingFeet(), 0.02, 0.08);
  for (int c = 0; c < 4; ++c) plan.setNextFoothold(c, standingFeet()[static_cast<size_t>(c)] + Vec3(0.1, 0.0, 0.0));
  const double dtau = 0.02;
  int touchdowns = 0;
  for (double t : {0.0, 0.137, 0.5}) {
    plan.fill(t, dtau, schedule);
    for (int i = 0; i < N; ++i) {
      for (int c = 0; c < 4; ++c) {
        const double ti = t + i * dtau;
        ASSERT_EQ(schedule.active(i, c), trot.stance(c, ti)) << t << " " << i << " " << c;
        if (schedule.active(i, c)) {
          Vec3 p;
          plan.footReference(c, ti, p);
          EXPECT_EQ(schedule.pointReference(i, c), p);
        }
        const bool lands = i + 1 < N && !trot.stance(c, ti) && trot.stance(c, ti + dtau);
        EXPECT_EQ(schedule.touchdown(i, c), lands);
        touchdowns += lands ? 1 : 0;
      }
    }
  }
  EXPECT_GT(touchdowns, 0);
  EXPECT_THROW(plan.fill(0.0, 0.0, schedule), Error);
}

}  // namespace
}  // namespace idmpc::test
