// The twist's optimal control problem (paper section 4.3, docs/experiments.md): the standing
// reference turned by the yaw reference (42), the costs (44) with Table 3, four point feet with
// Baumgarte's stabilisation, and the guesses and torques the loop starts from.

#include "idmpc/experiments/twist_experiment.hpp"

#include <cmath>
#include <memory>
#include <vector>

#include "idmpc/ocp/inequalities.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/rnea.hpp"

namespace idmpc::experiments {

namespace {

const char* kFeet[4] = {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"};

}  // namespace

// Table 3's joint references, by name.
VectorX twistStandingConfiguration(const Model& model, double height) {
  VectorX q = neutralConfiguration(model);
  q[2] = height;
  const std::pair<const char*, double> joints[] = {
      {"LF_HAA", 0.0315},  {"LF_HFE", 0.4},  {"LF_KFE", -0.806}, {"LH_HAA", 0.0315},
      {"LH_HFE", -0.4},    {"LH_KFE", 0.806}, {"RF_HAA", -0.0315}, {"RF_HFE", 0.4},
      {"RF_KFE", -0.806},  {"RH_HAA", -0.0315}, {"RH_HFE", -0.4}, {"RH_KFE", 0.806}};
  for (const auto& [name, value] : joints) q[model.joints[model.jointIndex(name)].idx_q] = value;
  return q;
}

double yawReference(const TwistSettings& s, double t, double* rate) {
  const bool on = t >= s.t1 && t <= s.t1 + s.t2;
  const double w = 2.0 * M_PI / s.period;
  if (rate) *rate = on ? s.yaw_amplitude * w * std::cos(w * (t - s.t1)) : 0.0;
  return on ? s.yaw_amplitude * std::sin(w * (t - s.t1)) : 0.0;
}

namespace {

// The problem's settings: Baumgarte's gains, the four point feet, the derivatives.
InverseDynamicsOcpSettings twistOcpSettings(const TwistSettings& s) {
  InverseDynamicsOcpSettings os;
  os.N = s.N;
  os.baumgarte = {s.k_v, s.k_q};
  os.derivatives = s.derivatives_vjp ? DerivativeMode::VectorJacobian : DerivativeMode::FullMatrix;
  os.threads = s.threads;
  os.terminal_ramp = s.terminal_ramp;
  for (const char* foot : kFeet) {
    Contact c;
    c.frame = foot;
    os.contacts.push_back(c);
  }
  return os;
}

// Costs (44) with Table 3: the standing configuration turned by the yaw reference (42).
void twistCosts(const Model& model, const TwistSettings& s, CostSum& stage, CostSum& terminal) {
  const int nq = model.nq, nv = model.nv;
  const VectorX qref0 = twistStandingConfiguration(model, s.base_height);
  const Reference qref = Reference::function(nq, [qref0, s](double t, Eigen::Ref<VectorX> out) {
    out = qref0;
    const double th = yawReference(s, t);
    out[5] = std::sin(0.5 * th);
    out[6] = std::cos(0.5 * th);
  });
  const Reference vref = Reference::function(nv, [s](double t, Eigen::Ref<VectorX> out) {
    out.setZero();
    double rate = 0.0;
    yawReference(s, t, &rate);
    out[5] = rate;
  });
  VectorX qw = VectorX::Constant(nq, 0.1);
  qw.head<7>() << 1, 1, 10, 100, 100, 100, 100;
  VectorX vw = VectorX::Constant(nv, 0.1);
  vw.head<6>().setConstant(10.0);
  VectorX aw = VectorX::Constant(nv, 0.01);
  aw.head<6>().setConstant(0.1);
  const auto q_res = std::make_shared<ConfigurationResidual>(model, qref);
  const auto v_res = std::make_shared<VariableResidual>(KnotVariable::Velocity, nv, vref);
  stage.add("configuration", q_res, Weight::diagonal(qw));
  stage.add("velocity", v_res, Weight::diagonal(vw));
  stage.add("acceleration", std::make_shared<VariableResidual>(KnotVariable::Acceleration, nv), Weight::diagonal(aw));
  // Table 3 prints Q_u = 1e-4 I_16; u has nv = 18 entries here.
  stage.add("torque", std::make_shared<VariableResidual>(KnotVariable::Torque, nv), Weight::scaledIdentity(nv, 1e-4));
  stage.add("force", std::make_shared<VariableResidual>(KnotVariable::Force, 12), Weight::scaledIdentity(12, 1e-4));
  terminal.add("configuration", q_res, Weight::diagonal(s.terminal_weight * qw));
  terminal.add("velocity", v_res, Weight::diagonal(s.terminal_weight * vw));
}

}  // namespace

VectorX restingGuess(const Model& model, const InverseDynamicsOcp& ocp) {
  VectorX U = VectorX::Zero(ocp.dimU());
  const ContactSchedule& schedule = ocp.contactSchedule();
  const int contacts = schedule.numContacts();
  if (contacts == 0) return U;
  const double fz = model.totalMass() * -model.gravity.z() / contacts;
  IdBlocks<VectorX> b = ocp.blocks(U);
  for (int i = 0; i < ocp.N(); ++i) {
    for (int c = 0; c < contacts; ++c) b.f(i, c)[2] = fz;
  }
  return U;
}

TwistProblem makeTwistProblem(const Model& model, const TwistSettings& s, const VectorX& q0) {
  TwistProblem problem;
  const InverseDynamicsOcpSettings os = twistOcpSettings(s);
  CostSum stage, terminal;
  twistCosts(model, s, stage, terminal);
  InequalityConstraints inequalities;
  if (s.inequalities) {
    inequalities = contactForceTerms(os.contacts, s.friction_mu);
    inequalities.push_back(std::make_shared<TorqueLimits>(model));
  }
  problem.ocp = std::make_unique<InverseDynamicsOcp>(model, stage, terminal, os, EqualityConstraints{}, inequalities);
  // Four stance feet at every stage, held where they are at q0 (the contact schedule).
  Data data(model);
  forwardKinematics(model, data, q0);
  updateFramePlacements(model, data);
  ContactSchedule& schedule = problem.ocp->contactSchedule();
  for (const char* foot : kFeet) {
    const Vec3 p = data.oMf[model.frameIndex(foot)].p;
    schedule.setPointReference(schedule.index(foot), p);
    problem.feet.push_back(p);
  }
  problem.solver.sampling_period = s.sampling_period;
  problem.solver.h = s.h;
  problem.solver.kmax = s.kmax;
  problem.solver.horizon.Tf = s.Tf;
  problem.solver.horizon.alpha = s.alpha;
  problem.solver.newton_max_iterations = 20;
  problem.solver.newton_tolerance = 1e-6;
  problem.U0 = restingGuess(model, *problem.ocp);  // at rest, a quarter of the weight on each foot
  return problem;
}

VectorX standingTorque(const Model& model, const VectorX& q) {
  Data d(model);
  std::vector<FrameForce> feet;
  for (const char* foot : kFeet) feet.push_back({model.frameIndex(foot), ContactType::Point});
  VectorX f = VectorX::Zero(12);
  for (int c = 0; c < 4; ++c) f[3 * c + 2] = model.totalMass() * -model.gravity.z() / 4.0;
  const VectorX zero = VectorX::Zero(model.nv);
  VectorX tau = rnea(model, d, q, zero, zero, feet, f);
  tau.head<6>().setZero();
  return tau;
}

}  // namespace idmpc::experiments
