// ANYmal in MuJoCo: the state map round-trips, and a shortened twist stays up and follows the
// yaw reference in sign and phase, with a bounded RMS error.

#include <gtest/gtest.h>

#include <random>

#include "idmpc/experiments/closed_loop.hpp"
#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/sim/mujoco_sim.hpp"
#include "idmpc/sim/rigid_body_sim.hpp"
#include "support/random_state.hpp"

#include <mujoco/mujoco.h>

#include "idmpc/error.hpp"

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

// The centre-of-mass velocity of the whole robot, from MuJoCo (body 1 is the base; its
// subtree is every moving body).
Vec3 comVelocity(MujocoSim& sim) {
  sim.forward();  // after mj_step, MuJoCo's derived velocities are still the previous step's
  mj_subtreeVel(sim.mjModel(), sim.mjData());
  return Vec3(sim.mjData()->subtree_linvel[3], sim.mjData()->subtree_linvel[4],
              sim.mjData()->subtree_linvel[5]);
}

// In the air (no contact), a push changes the robot's momentum by force x duration, only
// inside its window; a heavier base adds exactly its mass; MuJoCo's instability warning is
// reported as the plant's failure instead of a silent reset.
TEST(MujocoSim, PushMassScaleAndInstabilityAreWhatTheySay) {
  const Model model = loadModel("anymal");
  const std::string xml = modelDirectory() + "/anymal/anymal.xml";
  MujocoSim sim(model, xml, 5e-4);
  VectorX q = neutralConfiguration(model);
  q[2] = 50.0;  // far above the floor
  const VectorX v = VectorX::Zero(model.nv), tau = VectorX::Zero(model.nv);
  sim.reset(q, v);
  const double mass = mj_getTotalmass(sim.mjModel());
  const Vec3 force(3.0, -30.0, 5.0);
  sim.addExternalWrench({"base", force, Vec3::Zero(), 0.05, 0.15});
  sim.step(tau, 0.05);
  EXPECT_LT(std::abs(comVelocity(sim).y()), 1e-9);  // not yet
  sim.step(tau, 0.2);
  const Vec3 dv = comVelocity(sim) - Vec3(0.0, 0.0, model.gravity.z() * 0.25);
  EXPECT_LT((mass * dv - 0.1 * force).norm(), 2e-3 * force.norm()) << dv.transpose();
  EXPECT_TRUE(sim.failure().empty());
  EXPECT_THROW(sim.addExternalWrench({"no_such_body", force, Vec3::Zero(), 0.0, 1.0}), Error);
  EXPECT_THROW(sim.addExternalWrench({"base", force, Vec3::Zero(), 1.0, 0.5}), Error);

  const double base = sim.bodyMass("base");
  const VectorX q_before = sim.q(), v_before = sim.v();
  sim.scaleBodyMass("base", 1.2);
  EXPECT_NEAR(mj_getTotalmass(sim.mjModel()) - mass, 0.2 * base, 1e-12);
  EXPECT_EQ(sim.q(), q_before);  // the state is kept (MuJoCo's mj_setConst resets it)
  EXPECT_EQ(sim.v(), v_before);
  EXPECT_THROW(sim.scaleBodyMass("base", 0.0), Error);

  // A torque MuJoCo cannot integrate: its bad-acceleration warning resets the state; the
  // plant says so.
  sim.reset(q, v);
  sim.step(VectorX::Constant(model.nv, 1e300), 0.01);
  EXPECT_NE(sim.failure().find("unstable"), std::string::npos) << sim.failure();
  sim.reset(q, v);
  EXPECT_TRUE(sim.failure().empty());
}

// A heavier link and a payload mean the same to both plants: on the arm, MuJoCo's gravity
// force at rest (qfrc_bias) and mass matrix (mj_fullM) equal idmpc's RNEA and CRBA on the
// model RigidBodySim made of the same changes, and MuJoCo's total mass grows by them.
TEST(MujocoSim, PayloadAndMassScaleAgreeWithRigidBodySim) {
  const Model arm = buildChain(4, 1);
  MujocoSim mj(arm, modelDirectory() + "/arm/arm.xml", 1e-4);
  RigidBodySim rb(arm, 1e-4);
  const double mass = mj_getTotalmass(mj.mjModel());
  const Vec3 point(0.05, -0.03, 0.9);  // off the link's axis: the principal axes turn
  mj.addPayload("link4", 0.7, point);
  mj.scaleBodyMass("link2", 1.3);
  rb.addPayload("link4", 0.7, point);
  rb.scaleBodyMass("link2", 1.3);
  EXPECT_NEAR(mj_getTotalmass(mj.mjModel()) - mass, 0.7 + 0.3, 1e-12);
  EXPECT_NEAR(mj.bodyMass("link4"), rb.bodyMass("link4"), 1e-12);
  VectorX q(4);
  q << 0.4, -0.9, 1.3, 0.6;
  const VectorX zero = VectorX::Zero(4);
  mj.reset(q, zero);
  Data data(rb.model());
  const VectorX g = rnea(rb.model(), data, q, zero, zero);
  const VectorX bias = Eigen::Map<const VectorX>(mj.mjData()->qfrc_bias, 4);
  EXPECT_LT((bias - g).norm(), 1e-9 * g.norm()) << bias.transpose() << "\n" << g.transpose();
  MatrixX M_mj(4, 4);
  mj_fullM(mj.mjModel(), M_mj.data(), mj.mjData()->qM);  // symmetric: storage order is moot
  const MatrixX M = crba(rb.model(), data, q);
  EXPECT_LT((M_mj - M).norm(), 1e-9 * M.norm()) << M_mj << "\n" << M;
  EXPECT_THROW(mj.addPayload("link9", 1.0, point), Error);
  EXPECT_THROW(mj.addPayload("link4", -1.0, point), Error);
  EXPECT_THROW(mj.addPayload("link4", 1.0, Vec3(0, std::nan(""), 0)), Error);
}

// The closed-loop runner stops at a plant failure and says why, instead of going on from the
// state MuJoCo reset itself to.
TEST(MujocoSim, RunnerStopsAtMujocosInstabilityAndReportsIt) {
  const Model model = loadModel("anymal");
  MujocoSim sim(model, modelDirectory() + "/anymal/anymal.xml", 5e-4);
  VectorX q = neutralConfiguration(model);
  q[2] = 50.0;
  sim.reset(q, VectorX::Zero(model.nv));
  const VectorX calm = VectorX::Zero(model.nv), wild = VectorX::Constant(model.nv, 1e300);
  int observed = 0;
  auto control = [&](double t, const VectorX&, const VectorX&) {
    return experiments::ControlSample{t < 0.0124 ? &calm : &wild, 0.0, 0.0, 0};
  };
  auto observe = [&](const experiments::LoopPeriod&, const Plant&) { return ++observed > 0; };
  const experiments::LoopStats loop =
      experiments::runClosedLoop(sim, 0.0, 2.5e-3, 100, control, observe);
  EXPECT_EQ(loop.periods, 6);        // the sixth period's step failed ...
  EXPECT_EQ(observed, 5);            // ... and was not observed
  EXPECT_EQ(loop.failures, 1);
  EXPECT_NEAR(loop.first_failure_t, 0.0125, 1e-12);
  EXPECT_NE(loop.status().find("plant failure: MuJoCo: unstable"), std::string::npos)
      << loop.status();
}

// One meaning of ||F||: the log's residual columns are of F at the start of each update (the
// solution it started from, at the noisy, late state the controller got), the very F whose
// norm the controller returns and summary.json averages; their split adds up to it.
TEST(Twist, LogResidualIsTheControllersBeforeTheUpdate) {
  experiments::TwistSettings s;
  s.duration = 0.1;
  s.measurement = {1, 1e-3, 1e-3, 1e-2, 3};
  std::vector<experiments::TwistRow> log;
  const experiments::TwistSummary r = experiments::runTwist(s, &log, nullptr);
  ASSERT_EQ(r.failures, 0) << r.status;
  ASSERT_EQ(log.size(), 40u);
  double sum = 0.0;
  for (const experiments::TwistRow& row : log) {
    sum += row.residual_norm_before_update;
    const double split = std::hypot(row.residual_baumgarte_before_update,
                                    row.residual_without_baumgarte_before_update);
    EXPECT_NEAR(split, row.residual_norm_before_update, 1e-9 * row.residual_norm_before_update);
  }
  EXPECT_GT(r.mean_residual_norm_before_update, 0.0);
  EXPECT_NEAR(sum / log.size(), r.mean_residual_norm_before_update,
              1e-12 * r.mean_residual_norm_before_update);
}

void checkShortTwist(SolverKind solver, bool inequalities = false) {
  experiments::TwistSettings s;
  s.duration = 4.0;
  s.solver = solver;
  s.inequalities = inequalities;
  std::vector<experiments::TwistRow> log;
  const experiments::TwistSummary r = experiments::runTwist(s, &log, nullptr);
  EXPECT_EQ(r.failures, 0) << r.status;
  if (inequalities) {
    // Every plan's contact forces inside their cones (and pushing), its torques within 80 N m.
    EXPECT_GE(r.min_plan_contact_margin, -1e-6);
    EXPECT_GE(r.min_plan_torque_margin, -1e-6);
    EXPECT_LT(r.min_plan_contact_margin, 1e3) << "recorded";
    EXPECT_TRUE(r.success) << r.status;
  }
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
  ::testing::Test::RecordProperty("yaw_rms_error_rad", std::to_string(rms_error));
  ::testing::Test::RecordProperty("correlation", std::to_string(correlation));
  ::testing::Test::RecordProperty("mean_update_ms", std::to_string(r.mean_update_ms));
}

TEST(Twist, ShortTwistStaysUpAndFollowsTheYaw) { checkShortTwist(SolverKind::CGmres); }

// The same bars for the Newton real-time iteration (one Gauss-Newton step per update on the
// multiple-shooting form of the same problem, docs/newton.md).
TEST(Twist, NewtonShortTwistStaysUpAndFollowsTheYaw) { checkShortTwist(SolverKind::Newton); }

// With friction cones (mu = 0.6, the inscribed pyramid), unilateral normal forces and
// ANYmal's torque limits in the problem, by the interior point method (docs/inequalities.md).
TEST(Twist, NewtonShortTwistWithConesStaysInsideThem) {
  checkShortTwist(SolverKind::Newton, true);
}

// Perturbations the controller's model does not know (docs/experiments.md, "Perturbed
// twists"). Each run uses one thread so that ctest can run two of them at once.

// Measurement noise of 1 mrad / 1 mm / 0.01 from t = 0: survived with the terminal ramp; the
// same noise without it diverges in the first control periods (the short-horizon problems
// act as a velocity feedback too stiff for 400 Hz), and the torque bound then holds the
// controller's output to the safe torque instead of the plan's.
TEST(TwistPerturbed, NoiseFromTheStartIsSurvivedThanksToTheTerminalRamp) {
  experiments::TwistSettings s;
  s.threads = 1;
  s.duration = 1.0;
  s.measurement.sigma_angle = 1e-3;
  s.measurement.sigma_position = 1e-3;
  s.measurement.sigma_velocity = 1e-2;
  s.measurement.seed = 3;
  const experiments::TwistSummary r = experiments::runTwist(s, nullptr, nullptr);
  EXPECT_TRUE(r.success) << r.status << ", height " << r.min_base_height_m << " .. "
                         << r.max_base_height_m << ", slip " << r.max_foot_slip_m;
  EXPECT_EQ(r.torque_limit_periods, 0);
  EXPECT_LE(r.max_commanded_torque_nm, 80.0);
  EXPECT_LE(r.max_applied_torque_nm, r.max_commanded_torque_nm);

  s.terminal_ramp = 0.0;
  s.duration = 0.1;
  const experiments::TwistSummary without = experiments::runTwist(s, nullptr, nullptr);
  EXPECT_GT(without.failures, 0) << "the ramp is not what keeps the loop stable";
  EXPECT_LE(without.max_commanded_torque_nm, 80.0);  // bounded even while it fails
}

// A base 20 % heavier than the model: the integral action on the base height (an estimated
// extra weight the problem is told of) brings the height error over the last second under
// 3 cm (without it the base is 5 cm low at 4 s and still sinking).
TEST(TwistPerturbed, HeavierBaseSettlesWithin3cmOfTheReference) {
  experiments::TwistSettings s;
  s.threads = 1;
  s.duration = 4.0;
  s.mass_scale = 1.2;
  s.height_tol = 1.0;  // the transient sag is not the point here
  const experiments::TwistSummary r = experiments::runTwist(s, nullptr, nullptr);
  EXPECT_EQ(r.failures, 0) << r.status;
  EXPECT_LT(r.steady_height_error_m, 0.03) << "final height " << r.final_base_height_m;
  EXPECT_LT(r.max_foot_slip_m, s.slip_tol);
}

// A 30 N lateral push for 0.1 s, measured through a delay of four control periods.
TEST(TwistPerturbed, PushUnderFourPeriodsOfDelayIsSurvived) {
  experiments::TwistSettings s;
  s.threads = 1;
  s.duration = 1.5;
  s.push_force = 30.0;
  s.push_time = 0.5;
  s.measurement.delay_periods = 4;
  const experiments::TwistSummary r = experiments::runTwist(s, nullptr, nullptr);
  EXPECT_TRUE(r.success) << r.status << ", height " << r.min_base_height_m << " .. "
                         << r.max_base_height_m << ", slip " << r.max_foot_slip_m;
}

}  // namespace
}  // namespace idmpc::test
