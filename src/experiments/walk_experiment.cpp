#include "idmpc/experiments/walk_experiment.hpp"

#include "height_integral.hpp"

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

namespace {

// The gait's feet order (Gait::standard).
const char* kFeet[4] = {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"};

Mat3 yawRotation(double yaw) {
  Mat3 R = Mat3::Identity();
  R(0, 0) = R(1, 1) = std::cos(yaw);
  R(1, 0) = std::sin(yaw);
  R(0, 1) = -R(1, 0);
  return R;
}

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// The heading (yaw) of a base quaternion q[3..6] = (x, y, z, w).
double headingOf(const VectorX& q) {
  const Mat3 R = Quat(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

// The commanded path of the base (docs/walking.md, "References"): from (x0, y0, yaw0) at t0,
// constant velocity (vx, vy) in the heading frame and yaw rate wz. It is the cost's reference;
// the loop moves its start along the command every period and keeps it near the measured base.
struct BasePath {
  double t0 = 0.0, x0 = 0.0, y0 = 0.0, yaw0 = 0.0;
  double vx = 0.0, vy = 0.0, wz = 0.0, height = 0.48;

  // Position in the plane and heading at t.
  void at(double t, double& x, double& y, double& yaw) const {
    const double dt = t - t0;
    yaw = yaw0 + wz * dt;
    if (std::abs(wz * dt) < 1e-9) {
      x = x0 + (std::cos(yaw0) * vx - std::sin(yaw0) * vy) * dt;
      y = y0 + (std::sin(yaw0) * vx + std::cos(yaw0) * vy) * dt;
      return;
    }
    const double s = std::sin(yaw) - std::sin(yaw0), c = std::cos(yaw) - std::cos(yaw0);
    x = x0 + (vx * s + vy * c) / wz;
    y = y0 + (-vx * c + vy * s) / wz;
  }
};

// The command at t: zero while standing, ramped to the full command over ramp seconds.
void commandAt(const WalkSettings& s, double t, double& vx, double& vy, double& wz) {
  const double ramp = 1.0;
  const double k = std::clamp((t - s.stand_time) / ramp, 0.0, 1.0);
  vx = k * s.vx;
  vy = k * s.vy;
  wz = k * s.yaw_rate;
}

}  // namespace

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
  terminal.add("configuration", q_res, Weight::diagonal(s.terminal_weight * qw));
  terminal.add("velocity", v_res, Weight::diagonal(s.terminal_weight * vw));
  InequalityConstraints inequalities;
  if (s.inequalities) {
    inequalities = contactForceTerms(os.contacts, s.friction_mu);
    inequalities.push_back(std::make_shared<TorqueLimits>(model));
  }
  return std::make_unique<InverseDynamicsOcp>(model, stage, terminal, os, EqualityConstraints{}, inequalities);
}

Vec3 footPosition(const Model& model, Data& data, int c) {
  return data.oMf[model.frameIndex(kFeet[c])].p;
}

// The lowest point of the base box of the MJCF (models/anymal/anymal.xml: centre 0.08 m above
// the base frame, half sizes 0.2655, 0.135, 0.12): below 0 it would touch the floor, which
// the simulation does not model (only the feet collide).
double baseBoxBottom(const VectorX& q) {
  const Mat3 R = Quat(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
  const Vec3 half(0.2655, 0.135, 0.12);
  const double centre = q[2] + R(2, 2) * 0.08;
  return centre - (R.row(2).cwiseAbs().transpose().cwiseProduct(half)).sum();
}

}  // namespace

WalkSummary runWalk(const WalkSettings& s, std::vector<WalkRow>* log, std::ostream* progress) {
  validate(s);
  noteLoweredThreads(s.threads, progress);
  const Model model = loadModel("anymal");
  const int nq = model.nq, nv = model.nv;
  MujocoSim sim(model, modelDirectory() + "/anymal/anymal.xml", s.sim_timestep);
  sim.setEffortLimit(model.effort_limit);  // the motors saturate (docs/conventions.md, Plants)
  // A fixed camera on the middle of the commanded straight path, far enough back to see it
  // all (the video follows no body).
  VideoSettings camera;
  const double reach = 0.5 * std::hypot(s.vx, s.vy) * std::max(0.0, s.duration - s.stand_time);
  camera.lookat = Vec3(0.5 * s.vx * std::max(0.0, s.duration - s.stand_time),
                       0.5 * s.vy * std::max(0.0, s.duration - s.stand_time), 0.3);
  camera.distance = std::max(2.5, 1.6 * reach);
  camera.azimuth = 120.0;
  camera.elevation = -20.0;
  VideoRecorder video("walk", s.video, "", sim.mjModel(), s.sampling_period, camera, progress);

  // Settle on four feet as the twist does.
  TwistSettings stand;
  stand.base_height = s.base_height;
  stand.sampling_period = s.sampling_period;
  const VectorX q0 = settleOnFeet(model, stand, sim);
  const VectorX v0 = VectorX::Zero(nv);
  if (s.push_force != 0.0) {
    sim.addExternalWrench({"base", Vec3(0.0, s.push_force, 0.0), Vec3::Zero(), s.push_time,
                           s.push_time + s.push_duration});
  }

  Data data(model);
  forwardKinematics(model, data, q0);
  updateFramePlacements(model, data);
  std::vector<Vec3> feet;
  double ground = 0.0;
  // The hips of Raibert's heuristic: the standing feet in the heading frame, about the base.
  std::array<Vec3, 4> hip;
  const Mat3 R0 = yawRotation(headingOf(q0));
  for (int c = 0; c < 4; ++c) {
    feet.push_back(footPosition(model, data, c));
    ground += feet.back().z() / 4.0;
    hip[static_cast<size_t>(c)] = R0.transpose() * (feet.back() - q0.head<3>());
    hip[static_cast<size_t>(c)].z() = 0.0;
  }
  GaitPlan plan(Gait::standard(s.gait, s.stand_time, s.period, s.duty), feet, ground, s.swing_height);
  const Gait& gait = plan.gait();

  BasePath path;
  path.x0 = q0[0];
  path.y0 = q0[1];
  path.yaw0 = headingOf(q0);
  path.height = s.base_height;
  VectorX q_stand = twistStandingConfiguration(model, s.base_height);
  q_stand.head<2>() = q0.head<2>();

  std::unique_ptr<InverseDynamicsOcp> ocp = makeWalkProblem(model, s, q_stand, path, plan);
  ContactSchedule& schedule = ocp->contactSchedule();
  const double dtau = s.T / s.N;
  plan.fill(0.0, dtau, schedule);

  // The controller's torque check is a net for a diverged plan: the plan keeps ANYmal's effort
  // limits by its own inequality rows, up to the real-time iteration's inexactness (a newton
  // step leaves the plan a fraction of a N m past them at a switch), which the plant clips at
  // its actuators; past 1.2 times the limits the controller gives the safe torque.
  NmpcSettings ns;
  ns.torque_limit = 1.2 * model.effort_limit;
  MpcSolverSettings solver_settings;
  solver_settings.kind = SolverKind::Newton;
  solver_settings.newton.sampling_period = s.sampling_period;
  solver_settings.newton.horizon.Tf = s.T;
  solver_settings.newton.iterations = s.newton_iterations;
  const MpcSolverStack newton = makeMpcSolver(*ocp, solver_settings);
  NmpcController controller(*newton.solver, model, ns);
  controller.setSafeTorque(standingTorque(model, q0));
  // From rest, a quarter of the weight on each foot.
  const SolverStatus init = controller.initialize(0.0, q0, v0, restingGuess(model, *ocp));
  if (progress) *progress << "walk: Newton initialisation: " << solverStatusName(init) << "\n";

  WalkSummary summary;
  summary.initialization = solverStatusName(init);
  if (init != SolverStatus::Ok) summary.status = std::string("initialization: ") + solverStatusName(init);
  summary.cmd_vx = s.vx;
  summary.cmd_vy = s.vy;
  summary.cmd_yaw_rate = s.yaw_rate;
  summary.min_base_height_m = q0[2];

  const int steps = static_cast<int>(std::round(s.duration / s.sampling_period));
  HeightIntegral height(s.height_integral_gain, s.height_integral_limit, s.base_height, s.sampling_period, nv);
  double yaw_unwrapped = path.yaw0, yaw_prev = path.yaw0;
  // Per foot: the stance phase being measured for slip (its cycle, start, landing point).
  std::array<int, 4> slip_cycle{-1, -1, -1, -1};
  std::array<Vec3, 4> slip_origin;
  std::array<double, 4> slip_start{}, slip_max{};
  auto closeSlip = [&](int c, double t_end) {
    if (slip_cycle[c] < 0) return;
    summary.slips.push_back({c, slip_start[c], t_end, slip_max[c]});
    summary.max_slip_m = std::max(summary.max_slip_m, slip_max[c]);
    slip_cycle[c] = -1;
  };
  // The commanded path from the start (the ramped command integrated, without the loop's
  // corrections): the lateral drift is the base's distance across it, or from the start for a
  // turn on the spot.
  double cmd_x = q0[0], cmd_y = q0[1], cmd_yaw = headingOf(q0);
  // Velocity statistics over the last half of the run.
  double sum_vx = 0.0, sum_vy = 0.0, sum_wz = 0.0;
  int n_mean = 0;
  const double t_mean = 0.5 * s.duration;
  const InequalityConstraints& terms = ocp->stage().inequalities().terms();

  auto control = [&](double t, const VectorX& q, const VectorX& v) {
    // The command and the base path: moved along the command, kept within reach of the base.
    double vx, vy, wz;
    commandAt(s, t, vx, vy, wz);
    {
      double x, y, yaw;
      path.at(t, x, y, yaw);
      const double heading = headingOf(q);
      yaw_unwrapped += wrapAngle(heading - yaw_prev);
      yaw_prev = heading;
      const Eigen::Vector2d d = Eigen::Vector2d(x, y) - q.head<2>();
      const double reach = 0.15;
      const Eigen::Vector2d dc = d.norm() > reach ? Eigen::Vector2d(d * (reach / d.norm())) : d;
      path.t0 = t;
      path.x0 = q[0] + dc.x();
      path.y0 = q[1] + dc.y();
      path.yaw0 = yaw_unwrapped + std::clamp(yaw - yaw_unwrapped, -0.3, 0.3);
      path.vx = vx;
      path.vy = vy;
      path.wz = wz;
    }
    // Footholds: a foot in stance in a new cycle has landed where it is; every foot's next
    // foothold by Raibert's heuristic at its next touch-down.
    forwardKinematics(model, data, q);
    updateFramePlacements(model, data);
    const Mat3 Rb = Quat(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
    const Vec3 v_world = Rb * v.head<3>();
    for (int c = 0; c < 4 && !gait.standing(); ++c) {  // a standing gait keeps its feet
      const int n = gait.cycle(c, t);
      const bool on = gait.stance(c, t);
      if (on && n > plan.landedCycle(c)) plan.land(c, n, footPosition(model, data, c));
      const int n_td = plan.landedCycle(c);  // the swing of this cycle ends at the next landing
      const double t_td = gait.touchdown(c, n_td);
      if (!on && t_td - t < 0.3 * gait.swingDuration()) continue;  // late in the swing: keep it
      double x, y, yaw;
      path.at(t_td, x, y, yaw);
      const Mat3 Ry = yawRotation(yaw);
      const Vec3 r = Ry * hip[static_cast<size_t>(c)];
      Vec3 v_cmd = Ry * Vec3(path.vx, path.vy, 0.0);
      v_cmd += Vec3(-path.wz * r.y(), path.wz * r.x(), 0.0);
      Vec3 p = Vec3(x, y, 0.0) + r + 0.5 * gait.stanceDuration() * v_cmd;
      Vec3 dv = v_world - Ry * Vec3(path.vx, path.vy, 0.0);
      dv.z() = 0.0;
      p += s.raibert_gain * dv;
      plan.setNextFoothold(c, p);
    }
    plan.fill(t, dtau, schedule);
    height.update(q, *ocp);  // integral action on the base height, as the twist's
    const ControlOutput out = controller.update(t, q, v);
    summary.max_commanded_torque_nm = std::max(summary.max_commanded_torque_nm, out.torque->tail(nv - 6).cwiseAbs().maxCoeff());

    // What the plan asks (outside the timed update): its cone and torque margins.
    double cone0 = std::numeric_limits<double>::infinity();
    if (s.inequalities && out.status == ControlStatus::Ok) {
      VectorX x(nq + nv);
      x << q, v;
      newton.problem->evaluate(t, x, newton.newton->horizon(t), newton.newton->solution());
      for (int i = 0; i < s.N; ++i) {
        const VectorX& g = newton.problem->inequalityValues(i);
        int r = 0;
        for (size_t k = 0; k < terms.size(); ++k) {
          const auto& term = terms[k];
          const int contact = ocp->stage().inequalities().termContact(k);
          if (contact >= 0 && !schedule.active(i, contact)) {  // dropped: its rows read 1
            r += term->dim();
            continue;
          }
          const double m = g.segment(r, term->dim()).minCoeff();
          if (term->forceSlot() >= 0) {
            summary.min_plan_contact_margin = std::min(summary.min_plan_contact_margin, m);
            if (i == 0) cone0 = std::min(cone0, m);
          } else {
            summary.min_plan_torque_margin = std::min(summary.min_plan_torque_margin, m);
          }
          r += term->dim();
        }
      }
    }

    // Slip of the stance feet, the base, the log.
    WalkRow row;
    row.t = t;
    row.base_pos = q.head<3>();
    row.base_quat = q.segment<4>(3);
    row.yaw = yaw_unwrapped;
    const Mat3 Rh = yawRotation(headingOf(q));
    row.v_heading = Rh.transpose() * v_world;
    row.yaw_rate = (Rb * v.segment<3>(3)).z();
    row.cmd_vx = vx;
    row.cmd_vy = vy;
    row.cmd_yaw_rate = wz;
    const VectorX& f0 = newton.newton->solution().f[0];
    for (int c = 0; c < 4; ++c) {
      const Vec3 p = footPosition(model, data, c);
      row.foot_z[c] = p.z();
      row.stance[c] = gait.stance(c, t) ? 1 : 0;
      row.force[c] = schedule.active(0, c) ? Vec3(f0.segment<3>(3 * c)) : Vec3::Zero();
      const int n = gait.cycle(c, t);
      if (!row.stance[c] || n != slip_cycle[c]) closeSlip(c, t);
      if (row.stance[c] && slip_cycle[c] < 0 && p.z() < ground + 0.01 && n == plan.landedCycle(c)) {
        // The phase is measured from the first period its foot is down.
        if (n != slip_cycle[c]) {
          slip_cycle[c] = n;
          slip_origin[c] = p;
          slip_start[c] = t;
          slip_max[c] = 0.0;
        }
      }
      if (slip_cycle[c] >= 0) slip_max[c] = std::max(slip_max[c], (p - slip_origin[c]).head<2>().norm());
    }
    row.min_cone_margin = cone0;
    row.update_ms = out.update_ms;
    row.iterations = out.gmres_iterations;
    row.status = static_cast<int>(out.status);
    if (t >= t_mean) {
      sum_vx += row.v_heading.x();
      sum_vy += row.v_heading.y();
      sum_wz += row.yaw_rate;
      ++n_mean;
    }
    {
      const Eigen::Vector2d d = q.head<2>() - Eigen::Vector2d(cmd_x, cmd_y);
      const Eigen::Vector2d dir = yawRotation(cmd_yaw).topLeftCorner<2, 2>() * Eigen::Vector2d(s.vx, s.vy);
      const double across = dir.norm() > 0.0 ? std::abs(dir.x() * d.y() - dir.y() * d.x()) / dir.norm() : d.norm();
      summary.lateral_drift_m = std::max(summary.lateral_drift_m, across);
      const Eigen::Vector2d step = yawRotation(cmd_yaw).topLeftCorner<2, 2>() * Eigen::Vector2d(vx, vy);
      cmd_x += s.sampling_period * step.x();
      cmd_y += s.sampling_period * step.y();
      cmd_yaw += s.sampling_period * wz;
    }
    summary.min_base_height_m = std::min(summary.min_base_height_m, q[2]);
    if (baseBoxBottom(q) <= 0.0) summary.base_contact = true;
    if (progress && (static_cast<int>(std::lround(t / s.sampling_period)) + 1) % 200 == 0) {
      *progress << "walk: t = " << std::fixed << std::setprecision(2) << t << " s, x " << q[0] << " y "
                << q[1] << " z " << std::setprecision(3) << q[2] << ", v " << row.v_heading.x() << " "
                << row.v_heading.y() << ", yaw rate " << row.yaw_rate << ", update "
                << std::setprecision(2) << out.update_ms << " ms" << std::defaultfloat << "\n";
    }
    if (log) log->push_back(row);
    video.period(sim.mjData()->qpos);
    return controlSample(out);
  };
  auto observe = [&](const LoopPeriod& p, const Plant&) {
    // A fallen robot ends the run.
    return p.q[2] > 0.2;
  };
  const LoopStats loop = runClosedLoop(sim, 0.0, s.sampling_period, steps, control, observe);
  for (int c = 0; c < 4; ++c) closeSlip(c, loop.periods * s.sampling_period);
  summary.video = video.finish();
  summary.failures = loop.failures;
  if (summary.status == "ok") summary.status = loop.status();
  setTimings(loop, summary);
  summary.max_applied_torque_nm = loop.max_applied_torque;
  if (n_mean > 0) {
    summary.mean_vx = sum_vx / n_mean;
    summary.mean_vy = sum_vy / n_mean;
    summary.mean_yaw_rate = sum_wz / n_mean;
  }
  summary.vx_error_rel = s.vx != 0.0 ? std::abs(summary.mean_vx - s.vx) / std::abs(s.vx) : 0.0;
  summary.vy_error_rel = s.vy != 0.0 ? std::abs(summary.mean_vy - s.vy) / std::abs(s.vy) : 0.0;
  summary.yaw_rate_error_rel =
      s.yaw_rate != 0.0 ? std::abs(summary.mean_yaw_rate - s.yaw_rate) / std::abs(s.yaw_rate) : 0.0;
  summary.vx_error = std::abs(summary.mean_vx - s.vx);
  summary.vy_error = std::abs(summary.mean_vy - s.vy);
  summary.yaw_rate_error = std::abs(summary.mean_yaw_rate - s.yaw_rate);
  summary.distance_m = (sim.q().head<2>() - q0.head<2>()).norm();
  const bool velocity_ok =
      velocityWithinTolerance(s, summary.mean_vx, summary.mean_vy, summary.mean_yaw_rate);
  // A run without a successful update has shown nothing (docs/experiments.md, "At least one
  // update").
  summary.success = summary.updates > 0 && init == SolverStatus::Ok && summary.failures == 0 &&
                    loop.periods == steps &&
                    summary.min_base_height_m > s.min_height &&
                    !summary.base_contact && velocity_ok && summary.lateral_drift_m < s.drift_tol &&
                    summary.max_slip_m <= s.slip_tol && !(summary.min_plan_contact_margin < -s.cone_tol);
  return summary;
}
#else
WalkSummary runWalk(const WalkSettings&, std::vector<WalkRow>*, std::ostream*) {
  fail("walk: the closed loop needs MuJoCo, and this idmpc was built without it (install "
       "libmujoco-dev and libqhull-dev, then rebuild)");
}
#endif

}  // namespace idmpc::experiments
