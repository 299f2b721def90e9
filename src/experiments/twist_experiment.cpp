#include "idmpc/experiments/twist_experiment.hpp"

#include "idmpc/experiments/closed_loop.hpp"
#include "idmpc/experiments/settings_checks.hpp"
#include "idmpc/experiments/output_file.hpp"
#include "idmpc/experiments/statistics.hpp"
#include "height_integral.hpp"
#include "summary_json.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "idmpc/error.hpp"
#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/rnea.hpp"
#ifdef IDMPC_HAVE_MUJOCO
#include <mujoco/mujoco.h>

#include "idmpc/sim/mujoco_render.hpp"
#include "idmpc/sim/mujoco_sim.hpp"
#endif
#include "video_recorder.hpp"

namespace idmpc::experiments {

namespace {

const char* kFeet[4] = {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"};

double yawOf(const VectorX& q) {
  const Quat quat(q[6], q[3], q[4], q[5]);
  const Mat3 R = quat.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace

#ifdef IDMPC_HAVE_MUJOCO
VectorX settleOnFeet(const Model& model, const TwistSettings& s, MujocoSim& sim) {
  const int nq = model.nq, nv = model.nv;
  VectorX q0 = twistStandingConfiguration(model, s.base_height);
  const VectorX v0 = VectorX::Zero(nv);
  sim.reset(q0, v0);
  q0[2] -= sim.lowestCollisionPoint();
  sim.reset(q0, v0);
  const VectorX tau_static = standingTorque(model, q0);
  VectorX tau(nv);
  for (int k = 0; k < static_cast<int>(0.5 / s.sampling_period); ++k) {
    tau = tau_static;
    tau.tail(nv - 6) += 200.0 * (q0.tail(nq - 7) - sim.q().tail(nq - 7)) - 5.0 * sim.v().tail(nv - 6);
    sim.step(tau, s.sampling_period);
  }
  q0 = sim.q();
  sim.reset(q0, v0);
  return q0;
}

namespace {

// Snapshots like the paper's Fig. 3, at rest and at the quarter periods of the twist, when t
// is the control period closest to one of them.
void renderSnapshots(const TwistSettings& s, double t, MujocoSim& sim, const std::string& dir,
                     std::ostream* progress) {
  for (double ts : {0.0, s.t1 + 0.25 * s.period, s.t1 + 0.5 * s.period, s.t1 + 0.75 * s.period}) {
    if (std::abs(t - ts) >= 0.5 * s.sampling_period || ts >= s.duration) continue;
    std::ostringstream name;
    name << dir << "/snapshot_t" << std::fixed << std::setprecision(2) << ts << ".png";
    std::string why;
    if (!renderMujocoPng(sim.mjModel(), sim.mjData(), name.str(), 640, 480, Vec3(0, 0, 0.3), 1.8,
                         150.0, -25.0, &why) &&
        progress) {
      *progress << "twist: no snapshot: " << why << "\n";
    }
  }
}

// What the twist records of each control period: the residual blocks and the contact error
// at the updated solution (Fig. 5), foot slip, base height, the yaw against its reference,
// the log row and the progress line.
class TwistRecorder {
 public:
  TwistRecorder(const Model& model, const TwistSettings& s, InverseDynamicsOcp& ocp,
                const MpcSolverStack& stack, const std::vector<Vec3>& feet,
                TwistSummary& summary, std::vector<TwistRow>* log, std::ostream* progress)
      : model_(model), s_(s), ocp_(ocp), solver_(*stack.solver), cgmres_(stack.cgmres), newton_(stack.newton),
        feet_(feet),
        summary_(summary), log_(log), progress_(progress), data_(model),
        x_(model.nq + model.nv) {}

  /// Called with the measured state just before the controller's update: the point at which
  /// the update evaluates F first (ControlOutput::residual_norm, docs/experiments.md, "Common
  /// to all three"), kept so that the log's split of ||F|| is of that same F.
  void beforeUpdate(const VectorX& q_meas, const VectorX& v_meas) {
    x_ << q_meas, v_meas;
    U_before_ = newton_ ? newton_->solutionU() : cgmres_->solution();
  }

  bool operator()(const LoopPeriod& p, const Plant&) {
    const double t = p.t;
    const VectorX& q = p.q;
    // F(U, x, t) with U the solution the update started from and x the measured state, as
    // the update's first evaluation (cgmres_solver.hpp, residualNorm); its contact error too.
    // For Newton, U is its solution as the C/GMRES problem's U (the same optimum).
    const double horizon = solver_.horizon(t);
    ocp_.residual(t, x_, horizon, U_before_, F_);
    const ResidualNorms norms = ocp_.residualNorms(F_);
    double psi = 0.0;
    for (int i = 0; i < s_.N; ++i) psi += ocp_.contactError(i).squaredNorm();
    psi = std::sqrt(psi);
    psi_sum_ += psi;
    // Feet slip: horizontal motion of the feet from where they started.
    forwardKinematics(model_, data_, q);
    updateFramePlacements(model_, data_);
    double slip = 0.0;
    for (int c = 0; c < 4; ++c) {
      const Vec3 d = data_.oMf[model_.frameIndex(kFeet[c])].p - feet_[c];
      slip = std::max(slip, d.head<2>().norm());
    }
    summary_.max_foot_slip_m = std::max(summary_.max_foot_slip_m, slip);
    summary_.min_base_height_m = std::min(summary_.min_base_height_m, q[2]);
    summary_.max_base_height_m = std::max(summary_.max_base_height_m, q[2]);
    summary_.final_base_height_m = q[2];
    if (t >= s_.duration - 1.0) {  // the last second: the steady state
      height_error_sum_ += std::abs(q[2] - s_.base_height);
      ++height_n_;
    }
    const double yaw = yawOf(q), yaw_ref = yawReference(s_, t);
    if (t >= s_.t1 && t <= s_.t1 + s_.t2) {
      yaw_sq_ += (yaw - yaw_ref) * (yaw - yaw_ref);
      ++yaw_n_;
      summary_.yaw_amplitude_rad = std::max(summary_.yaw_amplitude_rad, std::abs(yaw));
    }
    if (log_) {
      const double T = horizon;
      log_->push_back({t, q.head<3>(), q.segment<4>(3), yaw, yaw_ref, norms.total,
                       norms.baumgarte, norms.without_baumgarte, psi, p.control.update_ms,
                       newton_ ? 0.0 : cgmres_->lastGmresRelativeResidual(), yawOf(ocp_.q(s_.N)),
                       yawReference(s_, t + T), slip, p.control.status});
    }
    if (progress_ && (p.k + 1) % 200 == 0) {
      *progress_ << "twist: t = " << std::fixed << std::setprecision(2) << t + s_.sampling_period
                 << " s, yaw " << std::setprecision(4) << yaw << " (ref " << yaw_ref
                 << "), height " << q[2] << " m, slip " << slip << " m, update "
                 << std::setprecision(1) << p.control.update_ms << " ms, ||F|| "
                 << std::scientific << std::setprecision(2) << p.control.residual_norm_before_update
                 << std::defaultfloat << "\n";
    }
    return true;
  }

  /// The means over the run of `periods` control periods.
  void finish(int periods) {
    summary_.mean_contact_error_before_update_m = periods > 0 ? psi_sum_ / periods : 0.0;
    summary_.yaw_rms_error_rad = yaw_n_ > 0 ? std::sqrt(yaw_sq_ / yaw_n_) : 0.0;
    summary_.steady_height_error_m = height_n_ > 0 ? height_error_sum_ / height_n_ : 0.0;
  }

 private:
  const Model& model_;
  const TwistSettings& s_;
  InverseDynamicsOcp& ocp_;
  const MpcSolver& solver_;
  const CGmresSolver* cgmres_;  // null for Newton
  NewtonMpc* newton_;           // null for C/GMRES
  const std::vector<Vec3>& feet_;
  TwistSummary& summary_;
  std::vector<TwistRow>* log_;
  std::ostream* progress_;
  Data data_;
  VectorX x_, U_before_, F_;
  double psi_sum_ = 0.0, yaw_sq_ = 0.0, height_error_sum_ = 0.0;
  int yaw_n_ = 0, height_n_ = 0;
};

}  // namespace

namespace {

// The perturbations of TwistSettings that act on the plant: a heavier base, a push.
void perturbPlant(const TwistSettings& s, MujocoSim& sim) {
  if (s.mass_scale != 1.0) sim.scaleBodyMass("base", s.mass_scale);
  if (s.push_force != 0.0) {
    sim.addExternalWrench({"base", Vec3(0.0, s.push_force, 0.0), Vec3::Zero(), s.push_time,
                           s.push_time + s.push_duration});
  }
}

// The plan's smallest inequality values (TwistSummary::min_plan_contact_margin and
// min_plan_torque_margin): the problem evaluated at the solution, outside the timed update.
void recordPlanMargins(ShootingProblem& problem, const NewtonMpc& newton, const InverseDynamicsOcp& ocp, double t,
                       const VectorX& q, const VectorX& v, TwistSummary& summary) {
  VectorX x(q.size() + v.size());
  x << q, v;
  problem.evaluate(t, x, newton.horizon(t), newton.solution());
  const InequalityConstraints& terms = ocp.stage().inequalities().terms();
  for (int i = 0; i < problem.N(); ++i) {
    const VectorX& g = problem.inequalityValues(i);
    int r = 0;
    for (const auto& term : terms) {
      double& margin = term->forceSlot() >= 0 ? summary.min_plan_contact_margin : summary.min_plan_torque_margin;
      margin = std::min(margin, g.segment(r, term->dim()).minCoeff());
      r += term->dim();
    }
  }
}

// The controller of the twist: C/GMRES with the paper's settings or the Newton iteration, the
// standing torque as its safe torque when the torque is bounded, initialised at (q0, 0).
struct TwistController {
  MpcSolverStack stack;
  std::unique_ptr<NmpcController> controller;
  SolverStatus init = SolverStatus::NotInitialized;
};

TwistController makeTwistController(const TwistSettings& s, const Model& model, TwistProblem& problem,
                                    const VectorX& q0, std::ostream* progress) {
  TwistController c;
  MpcSolverSettings solver_settings =
      experimentSolverSettings({s.solver, s.sampling_period, s.Tf, s.alpha, s.h, s.kmax, 0.0, s.newton_iterations});
  solver_settings.cgmres = problem.solver;
  c.stack = makeMpcSolver(*problem.ocp, solver_settings);
  NmpcSettings ns;
  if (!s.bound_torque) ns.torque_limit = VectorX::Constant(model.nv, std::numeric_limits<double>::infinity());
  c.controller = std::make_unique<NmpcController>(*c.stack.solver, model, ns);
  if (s.bound_torque) c.controller->setSafeTorque(standingTorque(model, q0));
  c.init = c.controller->initialize(0.0, q0, VectorX::Zero(model.nv), problem.U0);
  if (progress) {
    *progress << "twist: " << (c.stack.newton ? "Newton" : "Newton-GMRES") << " initialisation: "
              << solverStatusName(c.init) << ", residual " << c.stack.solver->residualNorm() << "\n";
  }
  return c;
}

// The loop's outcome in the summary. A run without a successful update has shown nothing
// (docs/experiments.md, "At least one update").
void finishTwistSummary(const TwistSettings& s, const LoopStats& loop, TwistSummary& summary) {
  summary.failures = loop.failures;
  if (summary.status == "ok") summary.status = loop.status();
  setTimings(loop, summary);
  summary.max_applied_torque_nm = loop.max_applied_torque;
  summary.success = summary.updates > 0 && summary.failures == 0 &&
                    std::abs(summary.min_base_height_m - s.base_height) <= s.height_tol &&
                    std::abs(summary.max_base_height_m - s.base_height) <= s.height_tol &&
                    summary.max_foot_slip_m <= s.slip_tol && !(summary.min_plan_contact_margin < -s.cone_tol);
}

}  // namespace

TwistSummary runTwist(const TwistSettings& s, std::vector<TwistRow>* log, std::ostream* progress,
                      const std::string& snapshot_dir) {
  validate(s);
  noteLoweredThreads(s.threads, progress);
  const Model model = loadModel("anymal");
  MujocoSim sim(model, modelDirectory() + "/anymal/anymal.xml", s.sim_timestep);
  sim.setEffortLimit(model.effort_limit);  // the motors saturate (docs/conventions.md, Plants)
  // The video (docs/video.md) of the plant itself, from the snapshots' camera; made before the
  // run, so that a missing ffmpeg stops it before it starts.
  VideoSettings camera;
  camera.lookat = Vec3(0.0, 0.0, 0.3);
  camera.distance = 1.8;
  camera.azimuth = 150.0;
  camera.elevation = -25.0;
  VideoRecorder video("twist", s.video, "", sim.mjModel(), s.sampling_period, camera, progress);

  // Start at rest in the standing reference, the foot spheres touching the floor, settled.
  const VectorX q0 = settleOnFeet(model, s, sim);
  perturbPlant(s, sim);
  TwistProblem problem = makeTwistProblem(model, s, q0);
  InverseDynamicsOcp& ocp = *problem.ocp;
  const TwistController c = makeTwistController(s, model, problem, q0, progress);
  NmpcController& controller = *c.controller;

  TwistSummary summary;
  summary.initialization = solverStatusName(c.init);
  if (c.init != SolverStatus::Ok) summary.status = std::string("initialization: ") + solverStatusName(c.init);
  summary.min_base_height_m = summary.max_base_height_m = q0[2];
  Measurement sensor(model, s.measurement);
  VectorX q_meas(model.nq), v_meas(model.nv);
  HeightIntegral height(s.height_integral_gain, s.height_integral_limit, s.base_height, s.sampling_period, model.nv);
  TwistRecorder observe(model, s, ocp, c.stack, problem.feet, summary, log, progress);
  auto control = [&](double t, const VectorX& q, const VectorX& v) {
    sensor.measure(q, v, q_meas, v_meas);
    height.update(q_meas, ocp);
    observe.beforeUpdate(q_meas, v_meas);
    const ControlOutput out = controller.update(t, q_meas, v_meas);
    if (c.stack.newton && s.inequalities) {
      recordPlanMargins(*c.stack.problem, *c.stack.newton, ocp, t, q_meas, v_meas, summary);
    }
    if (out.status == ControlStatus::TorqueLimit) ++summary.torque_limit_periods;
    summary.max_commanded_torque_nm =
        std::max(summary.max_commanded_torque_nm, out.torque->tail(model.nv - 6).cwiseAbs().maxCoeff());
    // Snapshots like the paper's Fig. 3, of the state at t (before this period's step): at
    // rest, then at the quarter periods of the twist.
    if (!snapshot_dir.empty()) renderSnapshots(s, t, sim, snapshot_dir, progress);
    video.period(sim.mjData()->qpos);  // the plant's state at t, posed in a data of its own
    return controlSample(out);
  };
  const int steps = static_cast<int>(std::round(s.duration / s.sampling_period));
  const LoopStats loop = runClosedLoop(sim, 0.0, s.sampling_period, steps, control, observe);
  summary.video = video.finish();
  observe.finish(loop.periods);
  summary.extra_weight_n = height.extraWeight();
  finishTwistSummary(s, loop, summary);
  return summary;
}
#else
TwistSummary runTwist(const TwistSettings&, std::vector<TwistRow>*, std::ostream*, const std::string&) {
  fail("twist: the closed loop needs MuJoCo, and this idmpc was built without it (install "
       "libmujoco-dev and libqhull-dev, then rebuild)");
}
#endif

void writeTwist(const std::string& dir, const TwistSettings& s, const TwistSummary& r,
                const std::vector<TwistRow>& log) {
  writeOutputFile("twist", dir + "/log.csv", [&](std::ostream& csv) {
    // The residual columns are of F at the start of each update (docs/experiments.md).
    csv << "t,x,y,z,qx,qy,qz,qw,yaw,yaw_ref,qz_ref,qw_ref,residual_norm_before_update,"
           "residual_baumgarte_before_update,residual_without_baumgarte_before_update,"
           "contact_error_before_update,update_ms,gmres_relres,plan_yaw_end,plan_yaw_end_ref,"
           "max_slip,status\n";
    csv << std::setprecision(9);
    for (const TwistRow& row : log) {
      csv << row.t << "," << row.base_pos.x() << "," << row.base_pos.y() << "," << row.base_pos.z()
          << "," << row.base_quat[0] << "," << row.base_quat[1] << "," << row.base_quat[2] << ","
          << row.base_quat[3] << "," << row.yaw << "," << row.yaw_ref << ","
          << std::sin(0.5 * row.yaw_ref) << "," << std::cos(0.5 * row.yaw_ref) << ","
          << row.residual_norm_before_update << "," << row.residual_baumgarte_before_update << ","
          << row.residual_without_baumgarte_before_update << "," << row.contact_error_before_update
          << "," << row.update_ms << "," << row.gmres_relres << ","
          << row.plan_yaw_end << "," << row.plan_yaw_end_ref << "," << row.max_slip << ","
          << row.status << "\n";
    }
  });
  nlohmann::json j;
  j["success"] = r.success;
  j["yaw_rms_error_rad"] = r.yaw_rms_error_rad;
  j["yaw_amplitude_rad"] = r.yaw_amplitude_rad;
  j["max_foot_slip_m"] = r.max_foot_slip_m;
  j["min_base_height_m"] = r.min_base_height_m;
  j["max_base_height_m"] = r.max_base_height_m;
  writeTimings(r, j);
  writeVideo(r.video, j);
  j["mean_contact_error_before_update_m"] = r.mean_contact_error_before_update_m;
  j["final_base_height_m"] = r.final_base_height_m;
  j["steady_height_error_m"] = r.steady_height_error_m;
  j["max_commanded_torque_nm"] = r.max_commanded_torque_nm;
  j["max_applied_torque_nm"] = r.max_applied_torque_nm;
  j["torque_limit_periods"] = r.torque_limit_periods;
  j["extra_weight_n"] = r.extra_weight_n;
  j["min_plan_contact_margin_n"] = finiteOrNull(r.min_plan_contact_margin);
  j["min_plan_torque_margin_nm"] = finiteOrNull(r.min_plan_torque_margin);
  j["inequalities"] = {{"on", s.inequalities}, {"friction_mu", s.friction_mu}};
  j["perturbations"] = {{"noise_angle_rad", s.measurement.sigma_angle},
                        {"noise_position_m", s.measurement.sigma_position},
                        {"noise_velocity", s.measurement.sigma_velocity},
                        {"noise_seed", s.measurement.seed},
                        {"delay_periods", s.measurement.delay_periods},
                        {"mass_scale", s.mass_scale},
                        {"push_force_n", s.push_force},
                        {"push_time_s", s.push_time},
                        {"push_duration_s", s.push_duration}};
  j["height_integral_gain"] = s.height_integral_gain;
  j["settings"] = settingsJson(twistSettingsTable(), s);
  writeOutputFile("twist", dir + "/summary.json",
                  [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

}  // namespace idmpc::experiments
