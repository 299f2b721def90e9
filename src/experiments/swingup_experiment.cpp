#include "idmpc/experiments/swingup_experiment.hpp"

#include "idmpc/experiments/closed_loop.hpp"
#include "idmpc/experiments/settings_checks.hpp"
#include "idmpc/experiments/output_file.hpp"
#include "idmpc/experiments/statistics.hpp"
#include "summary_json.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <ostream>

#include <nlohmann/json.hpp>

#include "idmpc/experiments/chain_problem.hpp"
#include "idmpc/error.hpp"
#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/ocp/forward_dynamics_ocp.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/builders.hpp"
#ifdef IDMPC_HAVE_MUJOCO
#include "idmpc/sim/mujoco_sim.hpp"
#endif
#include "video_recorder.hpp"
#include "idmpc/sim/rigid_body_sim.hpp"
#ifdef IDMPC_HAVE_IPOPT
#include "idmpc/baselines/ipopt_mpc.hpp"
#endif

namespace idmpc::experiments {

const char* formulationName(Formulation f) { return enumName(f, {"id", "fd"}); }

Formulation parseFormulation(const std::string& s) {
  if (s == "id") return Formulation::InverseDynamics;
  if (s == "fd") return Formulation::ForwardDynamics;
  if (s == "ipopt") {
    fail("'ipopt' is a solver, not a formulation: use --solver ipopt with --formulation id (Ipopt on the "
         "multiple-shooting problem) or fd (the paper's single shooting)");
  }
  fail("unknown formulation '", s, "' (use id or fd)");
}

namespace {

// The settings' perturbations, on either plant (the same API, bodies named as the links).
template <class Sim>
std::unique_ptr<Plant> perturbed(std::unique_ptr<Sim> sim, const Model& model, const SwingUpSettings& s) {
  sim->setEffortLimit(model.effort_limit);  // the motors saturate (docs/conventions.md)
  if (s.mass_scale != 1.0) sim->scaleBodyMass("link4", s.mass_scale);
  if (s.push_force != 0.0) {
    sim->addExternalWrench({"link4", Vec3(s.push_force, 0.0, 0.0), Vec3::Zero(), s.push_time,
                            s.push_time + s.push_duration});
  }
  return sim;
}

// The plant: idmpc's ABA + RK4 (sub-steps of a tenth of the period), or MuJoCo (validate()
// has refused any other name, and MuJoCo in a build without it).
std::unique_ptr<Plant> makeSwingUpPlant(const Model& model, const SwingUpSettings& s) {
#ifdef IDMPC_HAVE_MUJOCO
  if (s.plant == "mujoco") {
    return perturbed(std::make_unique<MujocoSim>(model, modelDirectory() + "/arm/arm.xml",
                                                 std::min(1e-4, s.sampling_period / 10.0)),
                     model, s);
  }
#endif
  return perturbed(std::make_unique<RigidBodySim>(model, s.sampling_period / 10.0), model, s);
}

// What the swing-up records of each control period: the log row, whether the arm is upright
// (and since when), and a progress line each second.
struct SwingUpRecorder {
  const SwingUpSettings& s;
  const std::string& formulation;
  std::vector<SwingUpRow>* log;
  std::ostream* progress;
  double upright_since = -1.0;

  bool operator()(const LoopPeriod& p, const Plant& plant) {
    const ControlSample& c = p.control;
    if (log) {
      log->push_back(
          {p.t, p.q, p.v, *c.torque, c.residual_norm_before_update, c.update_ms, c.status});
    }
    const double qerr = plant.q().cwiseAbs().maxCoeff();
    const double verr = plant.v().cwiseAbs().maxCoeff();
    const bool upright = std::isfinite(qerr) && qerr < s.success_q_tol && verr < s.success_v_tol;
    if (upright && upright_since < 0.0) upright_since = p.t + s.sampling_period;
    if (!upright) upright_since = -1.0;
    if (progress && (p.k + 1) % 1000 == 0) {
      *progress << "swingup[" << formulation << "] t = " << std::fixed << std::setprecision(1)
                << p.t + s.sampling_period << " s, |q|max = " << std::setprecision(3) << qerr
                << " rad, update " << std::setprecision(3) << c.update_ms << " ms, ||F|| = "
                << std::scientific << std::setprecision(2) << c.residual_norm_before_update
                << std::defaultfloat << "\n";
    }
    return true;
  }
};

// The swing-up's solver: C/GMRES or Newton from the library's factory, or the Ipopt baseline
// (validate() has refused Ipopt in a build without it).
MpcSolverStack makeSwingUpSolver(const SwingUpSettings& s, OcpProblem& ocp) {
#ifdef IDMPC_HAVE_IPOPT
  if (s.solver == SolverKind::Ipopt) {
    IpoptMpcSettings is;
    is.horizon = {s.Tf, s.alpha, 1e-6};
    is.ipopt.tol = s.ipopt_tol;
    MpcSolverStack stack;
    stack.solver = makeIpoptMpc(ocp, is);
    return stack;
  }
#endif
  return makeMpcSolver(ocp, experimentSolverSettings({s.solver, s.sampling_period, s.Tf, s.alpha, s.h, s.kmax,
                                                      s.zeta, s.newton_iterations, s.threads}));
}

// The plan's largest torque at t, from its torque-limit rows (g = U -+ u), outside the timed
// update: for C/GMRES the rows of the residual at the updated U (its stages' g), for Newton
// the multiple-shooting problem's inequality values. -1 when nothing is recorded.
class PlannedTorque {
 public:
  PlannedTorque(const SwingUpSettings& s, OcpProblem& ocp, const MpcSolverStack& stack)
      : s_(s), ocp_(ocp), stack_(stack), x_(ocp.dimX()), F_(ocp.dimU()) {}

  double peak(double t, const VectorX& q, const VectorX& v) {
    if (s_.solver == SolverKind::Ipopt || s_.torque_limit <= 0.0) return -1.0;
    x_ << q, v;
    double peak = -1.0;
    if (stack_.cgmres) {
      ocp_.residual(t, x_, stack_.cgmres->horizon(t), stack_.cgmres->solution(), F_);
      for (int i = 0; i < s_.N; ++i) peak = std::max(peak, s_.torque_limit - ocp_.inequalityValues(i).minCoeff());
      return peak;
    }
    ShootingProblem& p = *stack_.problem;
    p.evaluate(t, x_, s_.Tf, stack_.newton->solution());
    for (int i = 0; i < p.N(); ++i) peak = std::max(peak, s_.torque_limit - p.inequalityValues(i).minCoeff());
    return peak;
  }

 private:
  const SwingUpSettings& s_;
  OcpProblem& ocp_;
  const MpcSolverStack& stack_;
  VectorX x_, F_;
};

// C/GMRES and Newton bounded by the model's effort limits and latched on a failure; the Ipopt
// baseline as the paper ran it, unbounded, its failed solves zero torque and the next period
// solving again (the plant saturates the torque whatever the solver).
NmpcSettings swingUpControllerSettings(const SwingUpSettings& s, const Model& model) {
  NmpcSettings ns;
  if (s.solver == SolverKind::Ipopt) {
    ns.torque_limit = VectorX::Constant(model.nv, std::numeric_limits<double>::infinity());
    ns.latch_failure = false;
  }
  return ns;
}

// The summary's start: the choices, and the initialisation's status (none for Ipopt).
SwingUpSummary startSummary(const SwingUpSettings& s, SolverStatus init, std::ostream* progress) {
  SwingUpSummary summary;
  summary.formulation = formulationName(s.formulation);
  summary.solver = solverKindName(s.solver);
  summary.status = "ok";
  if (s.solver == SolverKind::Ipopt) return summary;
  summary.initialization = solverStatusName(init);
  if (init != SolverStatus::Ok) {
    summary.status = std::string("initialization: ") + solverStatusName(init);
    if (progress) *progress << "swingup: initialisation " << solverStatusName(init) << "\n";
  }
  return summary;
}

// The loop's outcome in the summary. A run without a successful update has shown nothing
// (docs/experiments.md, "At least one update").
void finishSummary(const SwingUpSettings& s, const LoopStats& stats, const Plant& plant, double upright_since,
                   SwingUpSummary& summary) {
  summary.failures = stats.failures;
  summary.peak_applied_torque = stats.max_applied_torque;  // after the plant's saturation
  if (summary.status == "ok") summary.status = stats.status();
  setTimings(stats, summary);
  summary.final_q_error = plant.q().cwiseAbs().maxCoeff();
  summary.time_to_upright_s = upright_since;
  summary.success = summary.updates > 0 && upright_since >= 0.0 && upright_since <= s.duration - s.hold + 1e-9 &&
                    summary.failures == 0;
}

}  // namespace

SwingUpSummary runSwingUp(const SwingUpSettings& s, std::vector<SwingUpRow>* log,
                          std::ostream* progress) {
  validate(s);
  noteLoweredThreads(s.threads, progress);
#ifdef IDMPC_HAVE_MUJOCO
  // The video (docs/video.md) first: a missing ffmpeg stops the run before it starts. Side-on,
  // looking along +y at the x-z plane the arm swings in: the 8 m it sweeps fit the picture.
  VideoSettings camera;
  camera.lookat = Vec3(0.0, 0.0, -0.15);
  camera.distance = 12.0;
  camera.azimuth = 90.0;
  camera.elevation = -8.0;
  VideoRecorder video("swingup", s.video, modelDirectory() + "/arm/arm_view.xml", nullptr, s.sampling_period,
                      camera, progress);
#endif
  const Model model = buildChain(4, 1);
  ChainProblemSettings cs{s.N,  s.Qq, s.Qv, s.Qa, s.R, s.formulation == Formulation::ForwardDynamics,
                          s.derivatives_vjp, s.threads, s.torque_limit};
  cs.barrier = {s.barrier_weight, s.barrier_delta};
  const std::unique_ptr<OcpProblem> ocp = makeChainProblem(model, VectorX::Zero(model.nq), cs);
  const MpcSolverStack stack = makeSwingUpSolver(s, *ocp);
  NmpcController controller(*stack.solver, model, swingUpControllerSettings(s, model));
  VectorX q0(4);
  for (int k = 0; k < 4; ++k) q0[k] = s.q0[k];
  const VectorX v0 = VectorX::Zero(model.nv);
  // From U = 0 for C/GMRES and Ipopt, the state held for Newton: each solver's own guess.
  SwingUpSummary summary = startSummary(s, controller.initialize(0.0, q0, v0), progress);

  const std::unique_ptr<Plant> plant = makeSwingUpPlant(model, s);
  plant->reset(q0, v0);
  PlannedTorque planned(s, *ocp, stack);
  auto control = [&](double t, const VectorX& q, const VectorX& v) {
#ifdef IDMPC_HAVE_MUJOCO
    video.period(q.data());  // the state at t, before the period's step
#endif
    ControlSample c = controlSample(controller.update(t, q, v));
    summary.peak_planned_torque = std::max(summary.peak_planned_torque, planned.peak(t, q, v));
    return c;
  };
  SwingUpRecorder observe{s, summary.formulation, log, progress};
  const int steps = static_cast<int>(std::round(s.duration / s.sampling_period));
  const LoopStats stats = runClosedLoop(*plant, 0.0, s.sampling_period, steps, control, observe);
#ifdef IDMPC_HAVE_MUJOCO
  summary.video = video.finish();
#endif
  finishSummary(s, stats, *plant, observe.upright_since, summary);
  return summary;
}

void writeSwingUp(const std::string& dir, const SwingUpSettings& s, const SwingUpSummary& r,
                  const std::vector<SwingUpRow>& log) {
  writeOutputFile("swingup", dir + "/log.csv", [&](std::ostream& csv) {
    csv << "t,q1,q2,q3,q4,v1,v2,v3,v4,u1,u2,u3,u4,residual_norm_before_update,update_ms,status\n";
    csv << std::setprecision(9);
    for (const SwingUpRow& row : log) {
      csv << row.t;
      for (int k = 0; k < 4; ++k) csv << "," << row.q[k];
      for (int k = 0; k < 4; ++k) csv << "," << row.v[k];
      for (int k = 0; k < 4; ++k) csv << "," << row.u[k];
      csv << "," << row.residual_norm_before_update << "," << row.update_ms << "," << row.status
          << "\n";
    }
  });
  nlohmann::json j;
  j["formulation"] = r.formulation;
  j["solver"] = r.solver;
  j["success"] = r.success;
  j["time_to_upright_s"] = r.time_to_upright_s >= 0.0 ? nlohmann::json(r.time_to_upright_s)
                                                      : nlohmann::json(nullptr);
  j["final_q_error"] = r.final_q_error;
  j["peak_applied_torque"] = r.peak_applied_torque;
  j["peak_planned_torque"] = r.peak_planned_torque >= 0.0 ? nlohmann::json(r.peak_planned_torque)
                                                          : nlohmann::json(nullptr);
  j["torque_limit"] = s.torque_limit > 0.0 ? nlohmann::json(s.torque_limit) : nlohmann::json(nullptr);
  if (s.torque_limit > 0.0 && r.solver == "cgmres") {
    j["relaxed_barrier"] = {{"weight", s.barrier_weight}, {"delta", s.barrier_delta}};
  }
  writeTimings(r, j);
  writeVideo(r.video, j);
  j["settings"] = settingsJson(swingUpSettingsTable(), s);
  j["perturbations"] = {{"tip_mass_scale", s.mass_scale},
                        {"push_force_n", s.push_force},
                        {"push_time_s", s.push_time},
                        {"push_duration_s", s.push_duration}};
  writeOutputFile("swingup", dir + "/summary.json",
                  [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

}  // namespace idmpc::experiments
