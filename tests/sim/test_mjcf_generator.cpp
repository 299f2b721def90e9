// generateMjcf (sim/mjcf_generator.hpp) against idmpc's own dynamics: the text written from a
// Model alone compiles in MuJoCo, and with contacts off mj_inverse and mj_fullM equal rnea and
// crba on random states of every model. Then the actuators and joint ranges, the foot sites
// and geoms at the frames' placements, massless bodies and point masses, the errors, and a
// short drop of ANYmal onto the floor through MujocoSim::fromMjcfText.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/robot_file.hpp"
#include "idmpc/sim/mjcf_generator.hpp"
#include "idmpc/sim/mujoco_sim.hpp"
#include "support/mujoco_reference.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

constexpr int kStates = 20;
constexpr double kTol = 1e-9;
constexpr double kAnymalFootRadius = 0.031;

const std::vector<std::string> kAnymalFeet = {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};

// The feet each model gets: ANYmal's four, a sphere and a box elsewhere.
MjcfOptions optionsFor(const std::string& name) {
  MjcfOptions options;
  if (name == "anymal") {
    for (const std::string& foot : kAnymalFeet) {
      options.feet.push_back(MjcfFoot::sphere(foot, kAnymalFootRadius));
    }
  } else if (name == "odd") {
    options.feet.push_back(MjcfFoot::box("tool_frame", Vec3(0.02, 0.03, 0.01)));
    options.feet.push_back(MjcfFoot::sphere("link_b1b", 0.02));
  } else {
    options.feet.push_back(MjcfFoot::sphere("tip", 0.05));
  }
  return options;
}

// Dynamics of the generated model against rnea and crba; the largest errors, for the record.
struct Errors {
  double rnea = 0.0, crba = 0.0;
};

Errors compareDynamics(const Model& model, MujocoReference& mj, unsigned seed) {
  Data data(model);
  std::mt19937 rng(seed);
  Errors worst;
  for (int k = 0; k < kStates; ++k) {
    const State s = randomState(model, rng);
    const VectorX tau = rnea(model, data, s.q, s.v, s.a);
    const VectorX tau_mj = mj.inverseDynamics(s.q, s.v, s.a);
    const MatrixX M = crba(model, data, s.q);
    const MatrixX M_mj = mj.massMatrix(s.q);
    worst.rnea = std::max(worst.rnea, relativeError(tau_mj, tau));
    worst.crba = std::max(worst.crba, relativeError(M_mj, M));
    EXPECT_LT(relativeError(tau_mj, tau), kTol) << "state " << k << "\nidmpc  " << tau.transpose()
                                                << "\nmujoco " << tau_mj.transpose();
    EXPECT_LT(relativeError(M_mj, M), kTol) << "state " << k;
  }
  return worst;
}

class GeneratedMjcf : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (isRobotFile(GetParam())) {
      // A robot file of models/: its model and its feet.
      const RobotDescription robot = loadRobotFile(modelDirectory() + "/" + GetParam());
      model_ = std::make_unique<Model>(robot.model);
      options_ = mjcfOptionsFor(robot);
    } else {
      model_ = std::make_unique<Model>(loadModel(GetParam()));
      options_ = optionsFor(GetParam());
    }
    xml_ = generateMjcf(*model_, options_);
    mj_ = std::make_unique<MujocoReference>(*model_, MjcfSource{xml_, true});
  }
  std::unique_ptr<Model> model_;
  MjcfOptions options_;
  std::string xml_;
  std::unique_ptr<MujocoReference> mj_;
};

TEST_P(GeneratedMjcf, CompilesWithTheModelsSizesAndNames) {
  const mjModel* m = mj_->model();
  EXPECT_EQ(m->nq, model_->nq);
  EXPECT_EQ(m->nv, model_->nv);
  EXPECT_EQ(m->nbody, model_->nbodies);
  EXPECT_EQ(m->njnt, model_->nbodies - 1);
  EXPECT_EQ(m->opt.timestep, options_.timestep);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  EXPECT_EQ(m->opt.cone, mjCONE_ELLIPTIC);
  for (int i = 1; i < model_->nbodies; ++i) {
    EXPECT_GE(mj_name2id(m, mjOBJ_BODY, model_->body_names[i].c_str()), 1)
        << model_->body_names[i];
    const int jid = mj_name2id(m, mjOBJ_JOINT, model_->joint_names[i].c_str());
    ASSERT_GE(jid, 0) << model_->joint_names[i];
    EXPECT_EQ(m->jnt_bodyid[jid], mj_name2id(m, mjOBJ_BODY, model_->body_names[i].c_str()));
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[jid]], 0.0);
    EXPECT_EQ(m->dof_armature[m->jnt_dofadr[jid]], 0.0);
    EXPECT_EQ(m->dof_frictionloss[m->jnt_dofadr[jid]], 0.0);
  }
  // Only the feet and the floor are geoms.
  EXPECT_EQ(m->ngeom, static_cast<int>(options_.feet.size()) + 1);
  EXPECT_EQ(m->nsite, static_cast<int>(options_.feet.size()));
}

TEST_P(GeneratedMjcf, InverseDynamicsAndMassMatrixAreIdmpcs) {
  const Errors e = compareDynamics(*model_, *mj_, 1);
  std::printf("[ measured ] %s: max relative error rnea %.2e, crba %.2e\n", GetParam().c_str(),
              e.rnea, e.crba);
}

TEST_P(GeneratedMjcf, OneMotorPerActuatedJointWithItsRange) {
  const mjModel* m = mj_->model();
  int actuated = 0;
  for (int i = 1; i < model_->nbodies; ++i) {
    const JointModel& j = model_->joints[i];
    const std::string& name = model_->joint_names[i];
    const int jid = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (j.nv == 1) {
      const double lo = model_->lower_position_limit[j.idx_q];
      const double hi = model_->upper_position_limit[j.idx_q];
      const bool limited = std::isfinite(lo) && std::isfinite(hi);
      EXPECT_EQ(m->jnt_limited[jid] != 0, limited) << name;
      if (limited) {
        EXPECT_EQ(m->jnt_range[2 * jid], lo) << name;
        EXPECT_EQ(m->jnt_range[2 * jid + 1], hi) << name;
      }
    }
    const int aid = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    if (j.nv != 1 || model_->passive_v[j.idx_v]) {
      EXPECT_LT(aid, 0) << name << " is passive or not 1-dof but has a motor";
      continue;
    }
    ++actuated;
    ASSERT_GE(aid, 0) << name;
    EXPECT_EQ(m->actuator_trntype[aid], mjTRN_JOINT);
    EXPECT_EQ(m->actuator_trnid[2 * aid], jid);
    EXPECT_EQ(m->actuator_gear[6 * aid], 1.0);
    const double effort = model_->effort_limit[j.idx_v];
    ASSERT_TRUE(std::isfinite(effort) && effort > 0.0) << name;
    EXPECT_TRUE(m->actuator_ctrllimited[aid]) << name;
    EXPECT_TRUE(m->actuator_forcelimited[aid]) << name;
    EXPECT_EQ(m->actuator_ctrlrange[2 * aid], -effort) << name;
    EXPECT_EQ(m->actuator_ctrlrange[2 * aid + 1], effort) << name;
    EXPECT_EQ(m->actuator_forcerange[2 * aid + 1], effort) << name;
  }
  EXPECT_EQ(m->nu, actuated);
  EXPECT_EQ(m->nu, model_->nactuated());
}

TEST_P(GeneratedMjcf, FootSitesAndGeomsAreAtTheFrames) {
  const mjModel* m = mj_->model();
  Data data(*model_);
  std::mt19937 rng(3);
  for (int k = 0; k < 5; ++k) {
    const State s = randomState(*model_, rng);
    forwardKinematics(*model_, data, s.q);
    updateFramePlacements(*model_, data);
    mj_->update(s.q, s.v);
    for (const MjcfFoot& foot : options_.feet) {
      const int f = model_->frameIndex(foot.frame);
      const std::string& name = model_->frames[f].name;
      const SE3& oMf = data.oMf[f];
      EXPECT_LT((mj_->position(name) - oMf.p).norm(), 1e-12) << name;
      EXPECT_LT((mj_->rotation(name) - oMf.R).norm(), 1e-12) << name;
      const int g = mj_name2id(m, mjOBJ_GEOM, name.c_str());
      ASSERT_GE(g, 0) << name;
      const Vec3 geom_p = Eigen::Map<const Vec3>(mj_->data()->geom_xpos + 3 * g);
      EXPECT_LT((geom_p - oMf.p - oMf.R * foot.offset).norm(), 1e-12) << name;
      if (foot.shape == MjcfFoot::Shape::Sphere) {
        EXPECT_EQ(m->geom_type[g], mjGEOM_SPHERE);
        EXPECT_EQ(m->geom_size[3 * g], foot.radius);
      } else {
        EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
        EXPECT_EQ(Vec3(Eigen::Map<const Vec3>(m->geom_size + 3 * g)), foot.box_half_size);
      }
      EXPECT_EQ(m->geom_friction[3 * g], options_.friction);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models,
                         GeneratedMjcf,
                         ::testing::Values("anymal", "odd", "chain:6:2", "arm", "anymal/anymal.yaml",
                                           "anymal_c/anymal_c.yaml", "go1/go1.yaml", "solo12/solo12.yaml",
                                           "talos/talos.yaml", "panda/panda.yaml"),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.find('/'));
                           if (n != info.param) n += "_file";
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

// A tree with what MuJoCo refuses as it is: a massless body between two joints (a universal
// joint), a massless body with two children, a point mass (no rotational inertia), a thin rod
// (one zero principal moment) and a thin plate (A + B = C), on a free-flyer.
Model awkwardModel() {
  Model model;
  const Inertia none = Inertia::Zero();
  const Mat3 tilt = Eigen::AngleAxisd(0.4, Vec3(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  const Inertia box = Inertia::FromMassComInertia(2.0, Vec3(0.01, -0.02, 0.03),
                                                  Vec3(0.02, 0.03, 0.04).asDiagonal());
  const Inertia point_mass = Inertia::FromMassComInertia(0.5, Vec3(0.0, 0.0, -0.3), Mat3::Zero());
  const Mat3 rod_axes = tilt * Vec3(0.01, 0.01, 0.0).asDiagonal() * tilt.transpose();
  const Inertia rod = Inertia::FromMassComInertia(0.3, Vec3(0.0, 0.0, 0.1), rod_axes);
  const Inertia plate = Inertia::FromMassComInertia(0.4, Vec3(0.05, 0.0, 0.0),
                                                    Vec3(0.01, 0.02, 0.03).asDiagonal());
  auto at = [](const Mat3& R, double x, double y, double z) { return SE3(R, Vec3(x, y, z)); };
  const Mat3 E = Mat3::Identity();

  const int base =
      model.addBody(0, JointKind::FreeFlyer, Vec3::UnitZ(), SE3(), box, "root_joint", "base");
  const int cross = model.addBody(base, JointKind::Revolute, Vec3::UnitX(), at(tilt, 0.2, 0, -0.1),
                                  none, "u_x", "cross");
  const int tip = model.addBody(cross, JointKind::Revolute, Vec3::UnitY(), at(E, 0, 0.05, 0),
                                point_mass, "u_y", "point_mass");
  const int hub = model.addBody(base, JointKind::Prismatic, Vec3(0.0, 0.6, 0.8),
                                at(tilt.transpose(), -0.2, 0.1, 0), none, "slide", "hub");
  model.addBody(hub, JointKind::Revolute, Vec3::UnitZ(), at(tilt, 0, 0.1, 0), rod, "rod_joint",
                "rod");
  model.addBody(hub, JointKind::Revolute, Vec3::UnitX(), at(E, 0, -0.1, 0), plate, "plate_joint",
                "plate");
  model.addFrame(Frame{"toe", tip, at(E, 0, 0, -0.3), FrameKind::Operational});
  return model;
}

// What MuJoCo 2.2.2 refuses, which the bounds avoid: a moving body without mass, a point mass,
// a rod (one zero principal moment). A mass and moments of 1e-12 load.
TEST(GeneratedMjcfMassless, MujocoRefusesMovingBodiesWithoutMassOrAMoment) {
  const Model chain = loadModel("chain:2");
  auto text = [](const std::string& inertial) {
    return "<mujoco><compiler angle='radian' inertiafromgeom='false'/><worldbody><body>"
           "<joint name='joint1' type='hinge' axis='0 1 0'/>" + inertial +
           "<body pos='0 0 1'><joint name='joint2' type='hinge' axis='0 1 0'/>"
           "<inertial pos='0 0 0.5' mass='1' diaginertia='0.1 0.1 0.01'/></body>"
           "</body></worldbody></mujoco>";
  };
  for (const char* refused : {"<inertial pos='0 0 0' mass='0' diaginertia='0 0 0'/>",
                              "<inertial pos='0 0 0.5' mass='1' diaginertia='0 0 0'/>",
                              "<inertial pos='0 0 0.5' mass='1' diaginertia='0.1 0.1 0'/>"}) {
    EXPECT_THROW(MujocoReference(chain, MjcfSource{text(refused), true}), std::runtime_error)
        << refused;
  }
  const std::string tiny = "<inertial pos='0 0 0' mass='1e-12' diaginertia='1e-12 1e-12 1e-12'/>";
  EXPECT_NO_THROW(MujocoReference(chain, MjcfSource{text(tiny), true}));
}

TEST(GeneratedMjcfMassless, BoundedBodiesCompileAndKeepTheDynamics) {
  const Model model = awkwardModel();
  MjcfOptions options;
  options.feet.push_back(MjcfFoot::sphere("toe", 0.02));
  const std::string xml = generateMjcf(model, options);
  MujocoReference mj(model, MjcfSource{xml, true});
  // The bounded bodies got 1e-12 of the largest mass (2 kg) and the absolute bound 1e-13 on
  // their moments (1e-12 of the largest, 0.04 kg m^2, is below it); the others are unchanged.
  const mjModel* m = mj.model();
  const int cross = mj_name2id(m, mjOBJ_BODY, "cross");
  EXPECT_NEAR(m->body_mass[cross], 2e-12, 1e-24);
  EXPECT_EQ(m->body_mass[mj_name2id(m, mjOBJ_BODY, "base")], 2.0);
  EXPECT_EQ(m->body_mass[mj_name2id(m, mjOBJ_BODY, "point_mass")], 0.5);
  auto moments = [m](const char* body) {
    return Vec3(Eigen::Map<const Vec3>(m->body_inertia + 3 * mj_name2id(m, mjOBJ_BODY, body)));
  };
  EXPECT_EQ(moments("cross"), Vec3::Constant(1e-13));
  EXPECT_EQ(moments("point_mass"), Vec3::Constant(1e-13));
  EXPECT_EQ(moments("rod").minCoeff(), 1e-13);
  EXPECT_LT((moments("plate") - Vec3(0.01, 0.02, 0.03)).norm(), 1e-16);
  EXPECT_LT((moments("base") - Vec3(0.02, 0.03, 0.04)).norm(), 1e-16);
  const Errors e = compareDynamics(model, mj, 5);
  std::printf("[ measured ] massless and degenerate bodies: max relative error rnea %.2e, "
              "crba %.2e\n", e.rnea, e.crba);
}

TEST(GeneratedMjcfErrors, BadFeetAndInertiasAreErrors) {
  const Model anymal = loadModel("anymal");
  MjcfOptions options;
  options.feet.push_back(MjcfFoot::sphere("NO_SUCH_FOOT", 0.03));
  try {
    generateMjcf(anymal, options);
    FAIL() << "an unknown foot frame was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("NO_SUCH_FOOT"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("feet[0]"), std::string::npos) << e.what();
  }
  options.feet = {MjcfFoot::sphere("LF_FOOT", 0.0)};
  EXPECT_THROW(generateMjcf(anymal, options), Error);
  options.feet = {MjcfFoot::box("LF_FOOT", Vec3(0.01, -0.01, 0.01))};
  EXPECT_THROW(generateMjcf(anymal, options), Error);
  options.feet = {MjcfFoot::sphere("LF_FOOT", 0.03), MjcfFoot::sphere("LF_FOOT", 0.03)};
  EXPECT_THROW(generateMjcf(anymal, options), Error);
  options.feet.clear();
  options.timestep = 0.0;
  EXPECT_THROW(generateMjcf(anymal, options), Error);
  // odd's root link is welded to the world: not a foot.
  const Model odd = loadModel("odd");
  EXPECT_THROW(generateMjcf(odd, MjcfOptions{{MjcfFoot::sphere("root", 0.03)}}), Error);

  // Principal moments (1, 1, 3) are no rigid body's, and MuJoCo refuses them.
  Model bad;
  bad.addBody(0, JointKind::Revolute, Vec3::UnitZ(), SE3::Identity(),
              Inertia::FromMassComInertia(1.0, Vec3::Zero(), Vec3(1.0, 1.0, 3.0).asDiagonal()),
              "j", "b");
  EXPECT_THROW(generateMjcf(bad), Error);
  // A free-flyer placed away from the world origin cannot be a MuJoCo free joint.
  Model offset;
  offset.addBody(0, JointKind::FreeFlyer, Vec3::UnitZ(), SE3(Mat3::Identity(), Vec3(0.0, 0.0, 1.0)),
                 Inertia::FromMassComInertia(1.0, Vec3::Zero(), Mat3::Identity()), "root_joint",
                 "base");
  EXPECT_THROW(generateMjcf(offset), Error);
}

TEST(GeneratedMjcfSim, MujocoSimFromTheTextKeepsItsErrors) {
  const Model anymal = loadModel("anymal");
  // The file constructor as before.
  const MujocoSim from_file(anymal, modelDirectory() + "/anymal/anymal.xml");
  EXPECT_EQ(from_file.timestep(), 5e-4);
  try {
    MujocoSim missing(anymal, "/nonexistent/robot.xml");
    FAIL() << "a missing file was loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/robot.xml'"), std::string::npos);
  }
  EXPECT_THROW(MujocoSim::fromMjcfText(anymal, "<mujoco><worldbody>"), Error);
  EXPECT_THROW(MujocoSim::fromMjcfText(anymal, ""), Error);
  // Another model's text: the sizes disagree.
  EXPECT_THROW(MujocoSim::fromMjcfText(anymal, generateMjcf(loadModel("arm"))), Error);
}

// ANYmal through MujocoSim::fromMjcfText with spheres at its feet, reset in the standing
// posture of models/anymal/anymal.xml with the spheres `drop` above the floor.
struct DroppedAnymal {
  Model model = loadModel("anymal");
  std::unique_ptr<MujocoSim> sim;
  VectorX q_stand;
  double drop = 0.02;

  DroppedAnymal() {
    MjcfOptions options;
    for (const std::string& foot : kAnymalFeet) {
      options.feet.push_back(MjcfFoot::sphere(foot, kAnymalFootRadius));
    }
    sim = MujocoSim::fromMjcfText(model, generateMjcf(model, options));
    q_stand = neutralConfiguration(model);
    for (const std::string leg : {"LF", "RF", "LH", "RH"}) {
      const bool front = leg[1] == 'F', left = leg[0] == 'L';
      q_stand[model.joints[model.jointIndex(leg + "_HAA")].idx_q] = left ? 0.0315 : -0.0315;
      q_stand[model.joints[model.jointIndex(leg + "_HFE")].idx_q] = front ? 0.4 : -0.4;
      q_stand[model.joints[model.jointIndex(leg + "_KFE")].idx_q] = front ? -0.806 : 0.806;
    }
    Data data(model);
    forwardKinematics(model, data, q_stand);
    updateFramePlacements(model, data);
    double lowest = std::numeric_limits<double>::infinity();
    for (const std::string& foot : kAnymalFeet) {
      lowest = std::min(lowest, data.oMf[model.frameIndex(foot)].p.z());
    }
    q_stand[2] += kAnymalFootRadius + drop - lowest;
    sim->reset(q_stand, VectorX::Zero(model.nv));
  }
};

// With zero torque the feet land and stay on the floor. The legs then fold (nothing holds the
// joints, and only the feet collide), so the base keeps sinking.
TEST(GeneratedMjcfSim, AnymalLandsOnItsFeetWithZeroTorque) {
  DroppedAnymal a;
  MujocoSim& sim = *a.sim;
  EXPECT_EQ(sim.timestep(), MjcfOptions().timestep);
  EXPECT_NEAR(sim.lowestCollisionPoint(), a.drop, 1e-12);
  const double z0 = sim.q()[2];
  const VectorX zero = VectorX::Zero(a.model.nv);
  bool touched = false;
  for (int k = 0; k < 20; ++k) {
    sim.step(zero, 0.01);
    ASSERT_TRUE(sim.failure().empty()) << sim.failure();
    ASSERT_TRUE(sim.q().allFinite() && sim.v().allFinite());
    touched = touched || sim.mjData()->ncon >= 4;
    if (!touched) continue;
    // From the touch-down on, every sphere is on the floor (to its penetration).
    for (const std::string& foot : kAnymalFeet) {
      EXPECT_NEAR(sim.position(foot).z(), kAnymalFootRadius, 0.005) << foot << " at " << sim.time();
    }
  }
  EXPECT_TRUE(touched);
  EXPECT_NEAR(sim.time(), 0.2, 1e-9);
  EXPECT_LT(sim.q()[2], z0 - a.drop);
}

// Held by stiff joint springs around the standing posture, the robot lands and stops.
TEST(GeneratedMjcfSim, AnymalLandsAndStopsWhenItsJointsAreHeld) {
  DroppedAnymal a;
  MujocoSim& sim = *a.sim;
  const Model& model = a.model;
  const double kp = 1000.0, kd = 20.0;
  VectorX tau = VectorX::Zero(model.nv);
  for (int k = 0; k < 200; ++k) {
    for (int i = 2; i < model.nbodies; ++i) {  // the leg joints (body 1 is the base)
      const JointModel& j = model.joints[i];
      tau[j.idx_v] = kp * (a.q_stand[j.idx_q] - sim.q()[j.idx_q]) - kd * sim.v()[j.idx_v];
    }
    sim.step(tau, 1e-3);
  }
  ASSERT_TRUE(sim.failure().empty()) << sim.failure();
  ASSERT_TRUE(sim.q().allFinite() && sim.v().allFinite());
  EXPECT_GE(sim.mjData()->ncon, 4);
  EXPECT_LT(sim.v().norm(), 0.2);
  // Standing: the base about as high as it started less the drop, the spheres on the floor.
  EXPECT_NEAR(sim.q()[2], a.q_stand[2] - a.drop, 0.02);
  for (const std::string& foot : kAnymalFeet) {
    EXPECT_NEAR(sim.position(foot).z(), kAnymalFootRadius, 0.005) << foot;
  }
}

// MujocoSim refuses a bad timestep and a step of too many sub-steps, and reports a non-finite
// torque as a failure with the last finite state (docs/conventions.md, Plants).
TEST(GeneratedMjcfSim, NonFiniteInputIsRefusedOrAFailure) {
  const Model model = buildChain(2, 0);
  const std::string xml = generateMjcf(model);
  for (double bad : {std::nan(""), -1e-3, std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(MujocoSim::fromMjcfText(model, xml, bad), Error) << bad;
  }
  auto sim = MujocoSim::fromMjcfText(model, xml);
  sim->reset(VectorX::Constant(2, 0.2), VectorX::Zero(2));
  EXPECT_THROW(sim->step(VectorX::Zero(2), 1e9), Error);
  sim->step(VectorX::Zero(2), 0.01);
  const VectorX q = sim->q();
  sim->step(VectorX::Constant(2, std::nan("")), 0.01);
  EXPECT_NE(sim->failure().find("non-finite torque"), std::string::npos) << sim->failure();
  EXPECT_EQ(sim->q(), q);
  sim->reset(VectorX::Constant(2, 0.2), VectorX::Zero(2));
  EXPECT_TRUE(sim->failure().empty());
}

}  // namespace
}  // namespace idmpc::test
