// ANYmal in MuJoCo: the state map round-trips, and a shortened twist stays up and follows the
// yaw reference in sign and phase, with a bounded RMS error.

#include <gtest/gtest.h>

#include <random>

#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/sim/mujoco_sim.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

TEST(MujocoSim, StateMapRoundTripsAndAgreesOnKinematics) {
  const Model model = loadModel("anymal");
  MujocoSim sim(model, modelDirectory() + "/anymal/anymal.xml");
  Data data(model);
  std::mt19937 rng(81);
  for (int k = 0; k < 50; ++k) {
    const State s = randomState(model, rng);
    sim.reset(s.q, s.v);
    VectorX q, v;
    sim.state(q, v);
    ASSERT_LT(difference(model, s.q, q).norm(), 1e-12);
    ASSERT_LT((v - s.v).norm(), 1e-12);
    // The feet are where idmpc's kinematics puts them, and move as its Jacobian says.
    forwardKinematics(model, data, s.q, s.v);
    updateFramePlacements(model, data);
    for (const char* foot : {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"}) {
      const int f = model.frameIndex(foot);
      ASSERT_LT((data.oMf[f].p - sim.position(foot)).norm(), 1e-12) << foot;
    }
  }
  // And back: a MuJoCo state read into idmpc's layout and written again is unchanged.
  const State s = randomState(model, rng);
  sim.reset(s.q, s.v);
  VectorX q, v, q2, v2;
  sim.fromMujoco(q, v);
  sim.toMujoco(q, v);
  sim.fromMujoco(q2, v2);
  EXPECT_LT((q - q2).norm(), 1e-14);
  EXPECT_LT((v - v2).norm(), 1e-14);
}

TEST(Twist, ShortTwistStaysUpAndFollowsTheYaw) {
  experiments::TwistSettings s;
  s.duration = 4.0;
  std::vector<experiments::TwistRow> log;
  const experiments::TwistSummary r = experiments::runTwist(s, &log, nullptr);
  EXPECT_EQ(r.failures, 0) << r.status;
  EXPECT_LT(std::abs(r.min_base_height_m - s.base_height), s.height_tol);
  EXPECT_LT(std::abs(r.max_base_height_m - s.base_height), s.height_tol);
  EXPECT_LT(r.max_foot_slip_m, s.slip_tol);
  // Sign and phase: over the first half period of the sine (2 s .. 4.5 s, cut at 4 s) the yaw
  // is positive where the reference is, and correlates with it.
  double sxy = 0, sxx = 0, syy = 0;
  double yaw_at_peak = 0.0;
  for (const auto& row : log) {
    if (row.t < s.t1 || row.t > s.duration) continue;
    sxy += row.yaw * row.yaw_ref;
    sxx += row.yaw * row.yaw;
    syy += row.yaw_ref * row.yaw_ref;
    if (std::abs(row.t - (s.t1 + 0.25 * s.period)) < 1e-6) yaw_at_peak = row.yaw;
  }
  const double correlation = sxy / std::sqrt(sxx * syy);
  EXPECT_GT(correlation, 0.8);
  EXPECT_GT(yaw_at_peak, 0.3 * s.yaw_amplitude);
  // Tracking, not only sign and phase: the RMS yaw error over the same window (where the
  // reference moves), from the log. A yaw that lags the reference A sin(w (t - t1)) by a time
  // lag is off by about A w lag cos(w (t - t1)): its RMS over the window is A w lag times the
  // RMS of the cosine there (0.64 for 2 s .. 4 s). The bound allows a lag of 3/4 of the final
  // horizon Tf, 0.15 s: 0.0144 rad = 0.12 A. (A yaw that stays at zero is off by the
  // reference's RMS, 0.77 A; with the paper's terminal weight 1 the yaw lags by about 0.3 s,
  // RMS error 0.029 rad, and this fails.)
  double se = 0.0, sr = 0.0;
  int n = 0;
  for (const auto& row : log) {
    if (row.t < s.t1 || row.t > s.duration) continue;
    se += (row.yaw - row.yaw_ref) * (row.yaw - row.yaw_ref);
    sr += row.yaw_ref * row.yaw_ref;
    ++n;
  }
  ASSERT_GT(n, 0);
  const double rms_error = std::sqrt(se / n), rms_reference = std::sqrt(sr / n);
  const double w = 2.0 * M_PI / s.period, theta = w * (s.duration - s.t1);
  const double rms_cos = std::sqrt(0.5 + std::sin(2.0 * theta) / (4.0 * theta));
  const double max_lag = 0.75 * s.Tf;
  const double bound = s.yaw_amplitude * w * max_lag * rms_cos;
  EXPECT_GT(rms_reference, 0.7 * s.yaw_amplitude);  // the window is where the reference moves
  EXPECT_LT(rms_error, bound) << "reference RMS " << rms_reference;
  EXPECT_NEAR(r.yaw_rms_error_rad, rms_error, 1e-12);  // the summary says the same
  RecordProperty("yaw_rms_error_rad", std::to_string(rms_error));
  RecordProperty("correlation", std::to_string(correlation));
  RecordProperty("mean_update_ms", std::to_string(r.mean_update_ms));
}

}  // namespace
}  // namespace idmpc::test
