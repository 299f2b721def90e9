// ANYmal walking in MuJoCo (docs/walking.md): a short trot in the closed loop stays up, its
// stance feet hold, and every plan's contact force is in its cone. The long runs of the
// issue's bars are the `idmpc walk` command's (README).

#include <gtest/gtest.h>

#include <cstdio>

#include "idmpc/experiments/walk_experiment.hpp"

namespace idmpc::test {
namespace {

TEST(Walk, ShortTrotStaysUp) {
  experiments::WalkSettings s;
  s.gait = GaitKind::Trot;
  s.vx = 0.3;
  s.duration = 2.0;
  std::vector<experiments::WalkRow> log;
  const experiments::WalkSummary r = experiments::runWalk(s, &log, nullptr);
  std::printf("trot 2 s: status %s, min height %.3f m, max slip %.4f m, vx %.3f m/s, min cone margin %.3g N, "
              "update mean %.2f ms p99 %.2f ms\n",
              r.status.c_str(), r.min_base_height_m, r.max_slip_m, r.mean_vx, r.min_plan_contact_margin,
              r.mean_update_ms, r.p99_update_ms);
  ASSERT_EQ(static_cast<int>(log.size()), 800);
  EXPECT_EQ(r.failures, 0) << r.status;
  EXPECT_GT(r.min_base_height_m, s.min_height);
  EXPECT_FALSE(r.base_contact);
  EXPECT_LE(r.max_slip_m, s.slip_tol);
  // Every plan's force in its cone: the solver keeps the affine rows feasible
  // (docs/inequalities.md, "Affine rows"). (The run's success also asks for the commanded
  // velocity, which 2 s of a ramped command do not reach.)
  EXPECT_GE(r.min_plan_contact_margin, -s.cone_tol);
  // The feet did step: each foot has stance phases that ended and swings between them.
  int phases[4] = {0, 0, 0, 0};
  for (const experiments::StanceSlip& p : r.slips) ++phases[p.foot];
  for (int c = 0; c < 4; ++c) EXPECT_GE(phases[c], 3) << c;
  double top = 0.0;
  for (const experiments::WalkRow& row : log) top = std::max(top, row.foot_z[0] - log.front().foot_z[0]);
  EXPECT_GT(top, 0.5 * s.swing_height) << "LF lifted";
  EXPECT_GT(r.mean_vx, 0.0);
}

}  // namespace
}  // namespace idmpc::test
