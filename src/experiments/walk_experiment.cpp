#include "idmpc/experiments/walk_experiment.hpp"

#include "height_integral.hpp"
#include "walk_parts.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>

#include "idmpc/error.hpp"
#include "idmpc/experiments/closed_loop.hpp"
#include "idmpc/experiments/settings_checks.hpp"
#include "idmpc/experiments/twist_experiment.hpp"
#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/kinematics.hpp"
#ifdef IDMPC_HAVE_MUJOCO
#include <mujoco/mujoco.h>

#include "idmpc/sim/mujoco_sim.hpp"
#endif
#include "video_recorder.hpp"

namespace idmpc::experiments {

using namespace walk_parts;  // the loop's parts

bool velocityWithinTolerance(const WalkSettings& s, double mean_vx, double mean_vy,
                             double mean_yaw_rate) {
  // |mean - command| <= max(relative tolerance, absolute floor) (docs/walking.md, "Success").
  const auto within = [&](double mean, double command, double floor) {
    return std::abs(mean - command) <= std::max(s.velocity_tol * std::abs(command), floor);
  };
  return within(mean_vx, s.vx, s.velocity_floor) && within(mean_vy, s.vy, s.velocity_floor) &&
         within(mean_yaw_rate, s.yaw_rate, s.yaw_rate_floor);
}

#ifdef IDMPC_HAVE_MUJOCO
namespace {

// Each foot's frame on its reference curve (GaitPlan::footReference), in the stage and the
// terminal costs.
void addFootCosts(const Model& model, const WalkSettings& s, const GaitPlan& plan, CostSum& stage, CostSum& terminal) {
  for (int c = 0; c < 4; ++c) {
    const Reference pref = Reference::function(3, [&plan, c](double t, Eigen::Ref<VectorX> out) {
      Vec3 p;
      plan.footReference(c, t, p);
      for (int k = 0; k < 3; ++k) out[k] = p[k];  // (GCC 12 misreads a vectorised Vec3 copy here)
    });
    const auto swing = std::make_shared<FrameTranslationResidual>(model, kFeet[c], pref);
    stage.add(std::string("foot ") + kFeet[c], swing, Weight::scaledIdentity(3, s.swing_weight));
    terminal.add(std::string("foot ") + kFeet[c], swing, Weight::scaledIdentity(3, s.swing_weight));
  }
}

// The walking problem: the twist's stage (configuration, velocity, acceleration, torque and
// force terms) with the configuration in tangent form along the base path, a swing cost per
// foot on GaitPlan::footReference, the friction cones, unilateral forces and torque limits.
std::unique_ptr<InverseDynamicsOcp> makeWalkProblem(const Model& model, const WalkSettings& s,
                                                    const VectorX& q_stand, const BasePath& path,
                                                    const GaitPlan& plan) {
  const int nq = model.nq, nv = model.nv;
  InverseDynamicsOcpSettings os;
  os.N = s.N;
  os.baumgarte = {s.k_v, s.k_q};
  os.threads = s.threads;
  os.terminal_ramp = 0.0;
  for (const char* foot : kFeet) {
    Contact c;
    c.frame = foot;
    os.contacts.push_back(c);
  }
  const Reference qref = Reference::function(nq, [q_stand, &path](double t, Eigen::Ref<VectorX> out) {
    out = q_stand;
    double x, y, yaw;
    path.at(t, x, y, yaw);
    out[0] = x;
    out[1] = y;
    out[2] = path.height;
    out[3] = out[4] = 0.0;
    out[5] = std::sin(0.5 * yaw);
    out[6] = std::cos(0.5 * yaw);
  });
  const Reference vref = Reference::function(nv, [&path](double, Eigen::Ref<VectorX> out) {
    out.setZero();
    out[0] = path.vx;  // the base's velocity in its own axes (conventions)
    out[1] = path.vy;
    out[5] = path.wz;
  });
  VectorX qw = VectorX::Constant(nv, 1.0);
  qw.head<6>() << 20, 20, 100, 100, 100, 50;
  VectorX vw = VectorX::Constant(nv, 0.1);
  vw.head<6>() << 20, 20, 10, 10, 10, 20;
  VectorX aw = VectorX::Constant(nv, 0.001);
  aw.head<6>().setConstant(0.1);
  CostSum stage, terminal;
  const auto q_res = std::make_shared<ConfigurationResidual>(model, qref, ConfigurationError::Tangent);
  const auto v_res = std::make_shared<VariableResidual>(KnotVariable::Velocity, nv, vref);
  stage.add("configuration", q_res, Weight::diagonal(qw));
  stage.add("velocity", v_res, Weight::diagonal(vw));
  stage.add("acceleration", std::make_shared<VariableResidual>(KnotVariable::Acceleration, nv), Weight::diagonal(aw));
  stage.add("torque", std::make_shared<VariableResidual>(KnotVariable::Torque, nv), Weight::scaledIdentity(nv, 1e-4));
  stage.add("force", std::make_shared<VariableResidual>(KnotVariable::Force, 12), Weight::scaledIdentity(12, 1e-4));
  addFootCosts(model, s, plan, stage, terminal);
  terminal.add("configuration", q_res, Weight::diagonal(s.terminal_weight * qw));
  terminal.add("velocity", v_res, Weight::diagonal(s.terminal_weight * vw));
  InequalityConstraints inequalities;
  if (s.inequalities) {
    inequalities = contactForceTerms(os.contacts, s.friction_mu);
    inequalities.push_back(std::make_shared<TorqueLimits>(model));
  }
  return std::make_unique<InverseDynamicsOcp>(model, stage, terminal, os, EqualityConstraints{}, inequalities);
}

// The walk's closed loop: the problem, the controller and what each period measures.
class WalkLoop {
 public:
  WalkLoop(const WalkSettings& s, const Model& model, MujocoSim& sim, const VectorX& q0, std::ostream* progress)
      : s_(s), model_(model), sim_(sim), q0_(q0), data_(model), path_follower_(headingOf(q0)), drift_(q0),
        height_(s.height_integral_gain, s.height_integral_limit, s.base_height, s.sampling_period, model.nv) {
    makePlan();
    ocp_ = makeWalkProblem(model, s, standingReference(), path_, *plan_);
    plan_->fill(0.0, s.T / s.N, ocp_->contactSchedule());
    makeController(progress);
  }

  ControlSample period(double t, const VectorX& q, const VectorX& v, std::vector<WalkRow>* log, std::ostream* progress);
  void finish(const LoopStats& loop, int steps);
  WalkSummary& summary() { return summary_; }

 private:
  void makePlan();
  VectorX standingReference() const;
  void makeController(std::ostream* progress);
  WalkRow measure(double t, const VectorX& q, const VectorX& v, const ControlOutput& out, double vx, double vy,
                  double wz, const Mat3& Rb);

  const WalkSettings& s_;
  const Model& model_;
  MujocoSim& sim_;
  VectorX q0_;
  Data data_;
  std::array<Vec3, 4> hip_;  // the hips of Raibert's heuristic: the standing feet about the base
  std::unique_ptr<GaitPlan> plan_;
  BasePath path_;
  std::unique_ptr<InverseDynamicsOcp> ocp_;
  MpcSolverStack newton_;
  std::unique_ptr<NmpcController> controller_;
  SolverStatus init_ = SolverStatus::NotInitialized;
  PathFollower path_follower_;
  SlipMeter slip_;
  DriftMeter drift_;
  VelocityMean mean_;
  HeightIntegral height_;
  WalkSummary summary_;
};

void WalkLoop::makePlan() {
  forwardKinematics(model_, data_, q0_);
  updateFramePlacements(model_, data_);
  std::vector<Vec3> feet;
  double ground = 0.0;
  const Mat3 R0 = yawRotation(headingOf(q0_));
  for (int c = 0; c < 4; ++c) {
    feet.push_back(footPosition(model_, data_, c));
    ground += feet.back().z() / 4.0;
    hip_[static_cast<size_t>(c)] = R0.transpose() * (feet.back() - q0_.head<3>());
    hip_[static_cast<size_t>(c)].z() = 0.0;
  }
  plan_ = std::make_unique<GaitPlan>(Gait::standard(s_.gait, s_.stand_time, s_.period, s_.duty), feet, ground,
                                     s_.swing_height);
  path_.x0 = q0_[0];
  path_.y0 = q0_[1];
  path_.yaw0 = headingOf(q0_);
  path_.height = s_.base_height;
}

VectorX WalkLoop::standingReference() const {
  VectorX q_stand = twistStandingConfiguration(model_, s_.base_height);
  q_stand.head<2>() = q0_.head<2>();
  return q_stand;
}

// The controller's torque check is a net for a diverged plan: the plan keeps ANYmal's effort
// limits by its own inequality rows, up to the real-time iteration's inexactness (a Newton
// step leaves the plan a fraction of a N m past them at a switch), which the plant clips at
// its actuators; past 1.2 times the limits the controller gives the safe torque.
void WalkLoop::makeController(std::ostream* progress) {
  MpcSolverSettings solver_settings;
  solver_settings.kind = SolverKind::Newton;
  solver_settings.newton.sampling_period = s_.sampling_period;
  solver_settings.newton.horizon.Tf = s_.T;
  solver_settings.newton.iterations = s_.newton_iterations;
  newton_ = makeMpcSolver(*ocp_, solver_settings);
  NmpcSettings ns;
  ns.torque_limit = 1.2 * model_.effort_limit;
  controller_ = std::make_unique<NmpcController>(*newton_.solver, model_, ns);
  controller_->setSafeTorque(standingTorque(model_, q0_));
  // From rest, a quarter of the weight on each foot.
  init_ = controller_->initialize(0.0, q0_, VectorX::Zero(model_.nv), restingGuess(model_, *ocp_));
  if (progress) *progress << "walk: Newton initialisation: " << solverStatusName(init_) << "\n";
  summary_.initialization = solverStatusName(init_);
  if (init_ != SolverStatus::Ok) summary_.status = std::string("initialization: ") + solverStatusName(init_);
  summary_.cmd_vx = s_.vx;
  summary_.cmd_vy = s_.vy;
  summary_.cmd_yaw_rate = s_.yaw_rate;
  summary_.min_base_height_m = q0_[2];
}

ControlSample WalkLoop::period(double t, const VectorX& q, const VectorX& v, std::vector<WalkRow>* log,
                               std::ostream* progress) {
  double vx, vy, wz;
  commandAt(s_, t, vx, vy, wz);
  path_follower_.follow(path_, t, q, vx, vy, wz);
  forwardKinematics(model_, data_, q);
  updateFramePlacements(model_, data_);
  const Mat3 Rb = Quat(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
  planFootholds(model_, data_, s_, path_, hip_, t, Rb * v.head<3>(), *plan_);
  plan_->fill(t, s_.T / s_.N, ocp_->contactSchedule());
  height_.update(q, *ocp_);  // integral action on the base height, as the twist's
  const ControlOutput out = controller_->update(t, q, v);
  summary_.max_commanded_torque_nm =
      std::max(summary_.max_commanded_torque_nm, out.torque->tail(model_.nv - 6).cwiseAbs().maxCoeff());
  WalkRow row = measure(t, q, v, out, vx, vy, wz, Rb);
  if (progress && (static_cast<int>(std::lround(t / s_.sampling_period)) + 1) % 200 == 0) {
    *progress << "walk: t = " << std::fixed << std::setprecision(2) << t << " s, x " << q[0] << " y " << q[1]
              << " z " << std::setprecision(3) << q[2] << ", v " << row.v_heading.x() << " " << row.v_heading.y()
              << ", yaw rate " << row.yaw_rate << ", update " << std::setprecision(2) << out.update_ms << " ms"
              << std::defaultfloat << "\n";
  }
  if (log) log->push_back(row);
  return controlSample(out);
}

// The log row of the period, and the slip, velocity, drift and height it measures.
WalkRow WalkLoop::measure(double t, const VectorX& q, const VectorX& v, const ControlOutput& out, double vx, double vy,
                          double wz, const Mat3& Rb) {
  WalkRow row;
  row.min_cone_margin = s_.inequalities && out.status == ControlStatus::Ok
                            ? recordPlanMargins(*ocp_, newton_, t, q, v, summary_)
                            : std::numeric_limits<double>::infinity();
  row.t = t;
  row.base_pos = q.head<3>();
  row.base_quat = q.segment<4>(3);
  row.yaw = path_follower_.yaw();
  row.v_heading = yawRotation(headingOf(q)).transpose() * (Rb * v.head<3>());
  row.yaw_rate = (Rb * v.segment<3>(3)).z();
  row.cmd_vx = vx;
  row.cmd_vy = vy;
  row.cmd_yaw_rate = wz;
  const VectorX& f0 = newton_.newton->solution().f[0];
  const Gait& gait = plan_->gait();
  for (int c = 0; c < 4; ++c) {
    const Vec3 p = footPosition(model_, data_, c);
    row.foot_z[c] = p.z();
    row.stance[c] = gait.stance(c, t) ? 1 : 0;
    row.force[c] = ocp_->contactSchedule().active(0, c) ? Vec3(f0.segment<3>(3 * c)) : Vec3::Zero();
    slip_.update(c, t, row.stance[c] != 0, gait.cycle(c, t), plan_->landedCycle(c), p, plan_->groundHeight(),
                 summary_);
  }
  row.update_ms = out.update_ms;
  row.iterations = out.gmres_iterations;
  row.status = static_cast<int>(out.status);
  if (t >= 0.5 * s_.duration) mean_.add(row);
  summary_.lateral_drift_m = std::max(summary_.lateral_drift_m, drift_.update(s_, q, vx, vy, wz));
  summary_.min_base_height_m = std::min(summary_.min_base_height_m, q[2]);
  if (baseBoxBottom(q) <= 0.0) summary_.base_contact = true;
  return row;
}

// The loop's outcome in the summary. A run without a successful update has shown nothing
// (docs/experiments.md, "At least one update").
void WalkLoop::finish(const LoopStats& loop, int steps) {
  WalkSummary& r = summary_;
  for (int c = 0; c < 4; ++c) slip_.close(c, loop.periods * s_.sampling_period, r);
  r.failures = loop.failures;
  if (r.status == "ok") r.status = loop.status();
  setTimings(loop, r);
  r.max_applied_torque_nm = loop.max_applied_torque;
  if (mean_.n > 0) {
    r.mean_vx = mean_.vx / mean_.n;
    r.mean_vy = mean_.vy / mean_.n;
    r.mean_yaw_rate = mean_.wz / mean_.n;
  }
  const auto relative = [](double mean, double command) {
    return command != 0.0 ? std::abs(mean - command) / std::abs(command) : 0.0;
  };
  r.vx_error_rel = relative(r.mean_vx, s_.vx);
  r.vy_error_rel = relative(r.mean_vy, s_.vy);
  r.yaw_rate_error_rel = relative(r.mean_yaw_rate, s_.yaw_rate);
  r.vx_error = std::abs(r.mean_vx - s_.vx);
  r.vy_error = std::abs(r.mean_vy - s_.vy);
  r.yaw_rate_error = std::abs(r.mean_yaw_rate - s_.yaw_rate);
  r.distance_m = (sim_.q().head<2>() - q0_.head<2>()).norm();
  r.success = r.updates > 0 && init_ == SolverStatus::Ok && r.failures == 0 && loop.periods == steps &&
              r.min_base_height_m > s_.min_height && !r.base_contact &&
              velocityWithinTolerance(s_, r.mean_vx, r.mean_vy, r.mean_yaw_rate) && r.lateral_drift_m < s_.drift_tol &&
              r.max_slip_m <= s_.slip_tol && !(r.min_plan_contact_margin < -s_.cone_tol);
}

}  // namespace

WalkSummary runWalk(const WalkSettings& s, std::vector<WalkRow>* log, std::ostream* progress) {
  validate(s);
  noteLoweredThreads(s.threads, progress);
  const Model model = loadModel("anymal");
  MujocoSim sim(model, modelDirectory() + "/anymal/anymal.xml", s.sim_timestep);
  sim.setEffortLimit(model.effort_limit);  // the motors saturate (docs/conventions.md, Plants)
  // A fixed camera on the middle of the commanded straight path, far enough back to see it
  // all (the video follows no body).
  VideoSettings camera;
  const double walked = std::max(0.0, s.duration - s.stand_time);
  camera.lookat = Vec3(0.5 * s.vx * walked, 0.5 * s.vy * walked, 0.3);
  camera.distance = std::max(2.5, 1.6 * 0.5 * std::hypot(s.vx, s.vy) * walked);
  camera.azimuth = 120.0;
  camera.elevation = -20.0;
  VideoRecorder video("walk", s.video, "", sim.mjModel(), s.sampling_period, camera, progress);

  // Settle on four feet as the twist does.
  TwistSettings stand;
  stand.base_height = s.base_height;
  stand.sampling_period = s.sampling_period;
  const VectorX q0 = settleOnFeet(model, stand, sim);
  if (s.push_force != 0.0) {
    sim.addExternalWrench({"base", Vec3(0.0, s.push_force, 0.0), Vec3::Zero(), s.push_time,
                           s.push_time + s.push_duration});
  }
  WalkLoop walk(s, model, sim, q0, progress);
  auto control = [&](double t, const VectorX& q, const VectorX& v) {
    const ControlSample c = walk.period(t, q, v, log, progress);
    video.period(sim.mjData()->qpos);
    return c;
  };
  auto observe = [&](const LoopPeriod& p, const Plant&) { return p.q[2] > 0.2; };  // a fall ends the run
  const int steps = static_cast<int>(std::round(s.duration / s.sampling_period));
  const LoopStats loop = runClosedLoop(sim, 0.0, s.sampling_period, steps, control, observe);
  walk.summary().video = video.finish();
  walk.finish(loop, steps);
  return walk.summary();
}
#else
WalkSummary runWalk(const WalkSettings&, std::vector<WalkRow>*, std::ostream*) {
  fail("walk: the closed loop needs MuJoCo, and this idmpc was built without it (install "
       "libmujoco-dev and libqhull-dev, then rebuild)");
}
#endif

}  // namespace idmpc::experiments
