#include "ocp/ocp_fixtures.hpp"

#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/spatial/lie.hpp"

namespace idmpc::test {

VectorX anymalStanding(const Model& model) {
  VectorX q = neutralConfiguration(model);
  q[2] = 0.48;
  const std::pair<const char*, double> joints[] = {
      {"LF_HAA", 0.0315},  {"LF_HFE", 0.4},  {"LF_KFE", -0.806}, {"LH_HAA", 0.0315},
      {"LH_HFE", -0.4},    {"LH_KFE", 0.806}, {"RF_HAA", -0.0315}, {"RF_HFE", 0.4},
      {"RF_KFE", -0.806},  {"RH_HAA", -0.0315}, {"RH_HFE", -0.4}, {"RH_KFE", 0.806}};
  for (const auto& [name, value] : joints) q[model.joints[model.jointIndex(name)].idx_q] = value;
  return q;
}

OcpCase makeOcpCase(const std::string& name, bool fd) {
  OcpCase c;
  c.name = name;
  if (name == "arm") {
    c.model = std::make_unique<Model>(buildChain(4, 1));
  } else if (name == "chain16p4") {
    c.model = std::make_unique<Model>(buildChain(16, 4));
  } else if (name == "anymal") {
    c.model = std::make_unique<Model>(loadModel("anymal"));
  } else {
    c.model = std::make_unique<Model>(loadModel("odd"));
  }
  const Model& m = *c.model;
  const int nv = m.nv, nq = m.nq;
  const int nu = fd ? m.nactuated() : nv;
  if (name == "anymal") {
    VectorX qw = VectorX::Constant(nq, 0.1);
    qw.head<7>() << 1, 1, 10, 100, 100, 100, 100;
    const VectorX qref = anymalStanding(m);
    // A time-varying yaw reference, as in the twisting experiment.
    const Reference ref = Reference::function(nq, [qref](double t, Eigen::Ref<VectorX> out) {
      out = qref;
      const double th = 0.12 * std::sin(2.0 * M_PI * t / 5.0);
      out[5] = std::sin(0.5 * th);
      out[6] = std::cos(0.5 * th);
    });
    VectorX vw = VectorX::Constant(nv, 0.1);
    vw.head<6>().setConstant(10.0);
    VectorX aw = VectorX::Constant(nv, 0.01);
    aw.head<6>().setConstant(0.1);
    const auto q_res = std::make_shared<ConfigurationResidual>(m, ref);
    const auto v_res = std::make_shared<VariableResidual>(KnotVariable::Velocity, nv);
    c.stage.add("q", q_res, Weight::diagonal(qw));
    c.stage.add("v", v_res, Weight::diagonal(vw));
    c.stage.add("a", std::make_shared<VariableResidual>(KnotVariable::Acceleration, nv), Weight::diagonal(aw));
    c.stage.add("u", std::make_shared<VariableResidual>(KnotVariable::Torque, nu), Weight::scaledIdentity(nu, 1e-4));
    if (!fd) {
      c.stage.add("f", std::make_shared<VariableResidual>(KnotVariable::Force, 12), Weight::scaledIdentity(12, 1e-4));
    }
    // A kinematic term on the local-pass path (point contacts: worldMotionsFromLocal).
    c.stage.add("com", std::make_shared<CenterOfMassResidual>(m, Reference(Vec3(0.02, -0.01, 0.45))),
                Weight::scaledIdentity(3, 50.0));
    c.terminal.add("q", q_res, Weight::diagonal(qw));
    c.terminal.add("v", v_res, Weight::diagonal(vw));
    c.terminal.add("com", std::make_shared<CenterOfMassResidual>(m, Reference(Vec3(0.0, 0.0, 0.45))),
                   Weight::scaledIdentity(3, 20.0));
    for (const char* foot : {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"}) {
      Contact ct;
      ct.frame = foot;
      ct.p_ref = Vec3(0.46 * (foot[1] == 'F' ? 1 : -1), 0.26 * (foot[0] == 'L' ? 1 : -1), 0.0);
      c.contacts.push_back(ct);
    }
    return c;
  }
  VectorX qref = VectorX::Zero(nq);
  if (name != "odd") qref[0] = -M_PI / 2;
  const auto form = name == "chain16p4" ? ConfigurationError::Tangent : ConfigurationError::Coordinates;
  const auto q_res = std::make_shared<ConfigurationResidual>(m, Reference::constant(qref), form);
  const auto v_res = std::make_shared<VariableResidual>(KnotVariable::Velocity, nv);
  const int nr = q_res->dim();
  c.stage.add("q", q_res, Weight::scaledIdentity(nr, 1.0));
  c.stage.add("v", v_res, Weight::scaledIdentity(nv, 0.1));
  if (!fd) {
    c.stage.add("a", std::make_shared<VariableResidual>(KnotVariable::Acceleration, nv),
                Weight::scaledIdentity(nv, 0.005));
  }
  c.stage.add("u", std::make_shared<VariableResidual>(KnotVariable::Torque, nu), Weight::scaledIdentity(nu, 1e-2), 2.0);
  c.terminal.add("q", q_res, Weight::scaledIdentity(nr, 1.0));
  c.terminal.add("v", v_res, Weight::scaledIdentity(nv, 0.1));
  if (name == "chain16p4") {
    // A kinematic term without contacts (rnea's pass with an empty force list).
    c.stage.add("tip", std::make_shared<FrameTranslationResidual>(m, "tip", Reference(Vec3(0.3, 0.0, 0.8))),
                Weight::scaledIdentity(3, 5.0));
    c.terminal.add("tip", std::make_shared<FrameTranslationResidual>(m, "tip", Reference(Vec3(0.3, 0.0, 0.8))),
                   Weight::scaledIdentity(3, 5.0));
  }
  if (name == "odd") {
    if (!fd) {
      Contact ct;
      ct.frame = "tool_frame";
      ct.type = ContactType::Surface;
      ct.M_ref = SE3(exp3(Vec3(0.1, -0.2, 0.3)), Vec3(0.2, 0.1, 0.5));
      c.contacts.push_back(ct);
      c.stage.add("f", std::make_shared<VariableResidual>(KnotVariable::Force, 6), Weight::scaledIdentity(6, 1e-3));
    }
    // Kinematic terms that read the world pass's columns (frame velocity), a placement with a
    // moving reference, a full weight and a term weight.
    const Reference target = Reference::function(7, [](double t, Eigen::Ref<VectorX> out) {
      placementToVector(SE3(exp3(Vec3(0.2 * t, 0.1, -0.3)), Vec3(0.1, 0.3 * t, 0.4)), out);
    });
    MatrixX W = MatrixX::Identity(6, 6);
    W(0, 5) = W(5, 0) = 0.4;
    c.stage.add("tool", std::make_shared<FramePlacementResidual>(m, "tool_frame", target), Weight::full(W), 3.0);
    c.stage.add("tool_velocity", std::make_shared<FrameVelocityResidual>(m, "hand"), Weight::scaledIdentity(6, 0.5));
    c.stage.add("com", std::make_shared<CenterOfMassResidual>(m, Reference(Vec3(0.0, 0.1, 0.3))),
                Weight::scaledIdentity(3, 2.0));
    c.terminal.add("tool", std::make_shared<FramePlacementResidual>(m, "tool_frame", target),
                   Weight::scaledIdentity(6, 2.0));
    c.terminal.add("tool_velocity", std::make_shared<FrameVelocityResidual>(m, "link_b1"),
                   Weight::scaledIdentity(6, 0.5));
    c.constraints.push_back(std::make_shared<TestConstraint>());
  }
  return c;
}

}  // namespace idmpc::test
