// The robot files of models/ (docs/robot_file.md): every robot loads, its derivatives equal
// finite differences, and a model with locked joints (TALOS for walking) has the full model's
// dynamics with those joints held.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/reduced_model.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"
#include "idmpc/rbd/robot_file.hpp"
#include "idmpc/rbd/srdf.hpp"
#include "support/finite_differences.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

struct Expected {
  std::string file;
  int nv;
  size_t feet;
};

const std::vector<Expected>& robots() {
  static const std::vector<Expected> list = {
      {"anymal/anymal.yaml", 18, 4}, {"anymal_c/anymal_c.yaml", 18, 4}, {"go1/go1.yaml", 18, 4},
      {"solo12/solo12.yaml", 18, 4}, {"talos/talos.yaml", 20, 2},       {"panda/panda.yaml", 8, 0}};
  return list;
}

class RealRobot : public ::testing::TestWithParam<Expected> {
 protected:
  void SetUp() override { robot_ = loadRobotFile(modelDirectory() + "/" + GetParam().file); }
  RobotDescription robot_;
};

TEST_P(RealRobot, LoadsWithItsFeetOnTheGround) {
  const Model& model = robot_.model;
  EXPECT_EQ(model.nv, GetParam().nv);
  EXPECT_EQ(robot_.feet.size(), GetParam().feet);
  ASSERT_EQ(robot_.q_standing.size(), model.nq);
  EXPECT_TRUE(robot_.q_standing.allFinite());
  EXPECT_GT(model.totalMass(), 1.0);
  if (!robot_.feet.empty()) {
    EXPECT_GT(robot_.standing_height, 0.1);
    EXPECT_LT(robot_.standing_height, 1.5);
  }
  // Every foot is a frame of the model, within the limits of the standing state.
  for (const RobotFoot& f : robot_.feet) EXPECT_NO_THROW(model.frameIndex(f.name)) << f.name;
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    if (j.nq != 1) continue;
    EXPECT_GE(robot_.q_standing[j.idx_q], model.lower_position_limit[j.idx_q]) << model.joint_names[i];
    EXPECT_LE(robot_.q_standing[j.idx_q], model.upper_position_limit[j.idx_q]) << model.joint_names[i];
  }
}

TEST_P(RealRobot, DerivativesMatchFiniteDifferences) {
  const Model& model = robot_.model;
  Data data(model), fd(model);
  std::mt19937 rng(5);
  for (int s = 0; s < 3; ++s) {
    const State x = randomState(model, rng);
    computeRneaDerivatives(model, data, x.q, x.v, x.a);
    const MatrixX dq = fdConfiguration(model, x.q, [&](const VectorX& q) { return VectorX(rnea(model, fd, q, x.v, x.a)); });
    const MatrixX dv = fdVector(x.v, [&](const VectorX& v) { return VectorX(rnea(model, fd, x.q, v, x.a)); });
    EXPECT_LT(relativeError(data.dtau_dq, dq), 1e-6) << "rnea dq, state " << s;
    EXPECT_LT(relativeError(data.dtau_dv, dv), 1e-6) << "rnea dv, state " << s;
    computeAbaDerivatives(model, data, x.q, x.v, x.tau);
    const MatrixX adq = fdConfiguration(model, x.q, [&](const VectorX& q) { return VectorX(aba(model, fd, q, x.v, x.tau)); });
    const MatrixX adv = fdVector(x.v, [&](const VectorX& v) { return VectorX(aba(model, fd, x.q, v, x.tau)); });
    // ABA's derivatives carry M^-1, whose scale on the light grippers and feet is large.
    const double scale = std::max(1.0, adq.cwiseAbs().maxCoeff());
    EXPECT_LT((data.ddq_dq - adq).cwiseAbs().maxCoeff() / scale, 1e-6) << "aba dq, state " << s;
    EXPECT_LT((data.ddq_dv - adv).cwiseAbs().maxCoeff() / std::max(1.0, adv.cwiseAbs().maxCoeff()), 1e-6)
        << "aba dv, state " << s;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, RealRobot, ::testing::ValuesIn(robots()),
                         [](const ::testing::TestParamInfo<Expected>& info) {
                           std::string name = info.param.file.substr(0, info.param.file.find('/'));
                           return name;
                         });

// TALOS with its arms, head and grippers locked at half_sitting against the full model held
// there: RNEA and CRBA agree to 1e-9 (Pinocchio's buildReducedModel's contract).
TEST(LockJoints, ReducedTalosHasTheFullDynamicsWithTheJointsHeld) {
  const RobotDescription talos = loadRobotFile(modelDirectory() + "/talos/talos.yaml");
  UrdfOptions options;
  options.root = RootJoint::FreeFlyer;
  options.print_warnings = false;
  const Model full = loadUrdf(talos.urdf_path, options);
  const VectorX q_ref = groupStateConfiguration(full, readSrdf(talos.srdf_path), "half_sitting");
  const Model reduced = lockJoints(full, talos.locked_joints, q_ref);
  EXPECT_EQ(reduced.nv, full.nv - static_cast<int>(talos.locked_joints.size()));
  Data full_data(full), reduced_data(reduced);
  std::mt19937 rng(9);
  for (int s = 0; s < 10; ++s) {
    // A random state of the free joints; the locked ones stay at q_ref with zero v and a.
    State x = randomState(full, rng);
    VectorX q = q_ref, v = VectorX::Zero(full.nv), a = VectorX::Zero(full.nv);
    for (int i = 1; i < reduced.nbodies; ++i) {
      const JointModel& jf = full.joints[full.jointIndex(reduced.joint_names[i])];
      q.segment(jf.idx_q, jf.nq) = x.q.segment(jf.idx_q, jf.nq);
      v.segment(jf.idx_v, jf.nv) = x.v.segment(jf.idx_v, jf.nv);
      a.segment(jf.idx_v, jf.nv) = x.a.segment(jf.idx_v, jf.nv);
    }
    const VectorX qr = reducedConfiguration(full, reduced, q);
    const VectorX vr = reducedVelocity(full, reduced, v), ar = reducedVelocity(full, reduced, a);
    const VectorX tau_full = reducedVelocity(full, reduced, rnea(full, full_data, q, v, a));
    EXPECT_LT(relativeError(rnea(reduced, reduced_data, qr, vr, ar), tau_full), 1e-9) << "state " << s;
    const MatrixX M_full = crba(full, full_data, q);
    MatrixX M_sub(reduced.nv, reduced.nv);
    for (int i = 1; i < reduced.nbodies; ++i) {
      for (int k = 1; k < reduced.nbodies; ++k) {
        const JointModel &ri = reduced.joints[i], &rk = reduced.joints[k];
        const JointModel& fi = full.joints[full.jointIndex(reduced.joint_names[i])];
        const JointModel& fk = full.joints[full.jointIndex(reduced.joint_names[k])];
        M_sub.block(ri.idx_v, rk.idx_v, ri.nv, rk.nv) = M_full.block(fi.idx_v, fk.idx_v, fi.nv, fk.nv);
      }
    }
    EXPECT_LT(relativeError(crba(reduced, reduced_data, qr), M_sub), 1e-9) << "state " << s;
  }
  // Every frame stays where it was at q_ref: the locked joints' frames (now fixed frames), the
  // merged links and the operational frames.
  Data full_at_ref(full), reduced_at_ref(reduced);
  forwardKinematics(full, full_at_ref, q_ref);
  forwardKinematics(reduced, reduced_at_ref, reducedConfiguration(full, reduced, q_ref));
  int compared = 0;
  for (size_t k = 0; k < full.frames.size(); ++k) {
    const Frame& f = full.frames[k];
    FrameKind kind = f.kind;
    const bool locked = f.kind == FrameKind::Joint && !reduced.hasJoint(f.name);
    if (locked) kind = FrameKind::Fixed;
    const SE3 expected = framePlacement(full, full_at_ref, static_cast<int>(k));
    const SE3 got = framePlacement(reduced, reduced_at_ref, reduced.frameIndex(f.name, kind));
    EXPECT_LT((got.p - expected.p).norm(), 1e-12) << f.name;
    EXPECT_LT((got.R - expected.R).cwiseAbs().maxCoeff(), 1e-12) << f.name;
    ++compared;
  }
  EXPECT_EQ(compared, static_cast<int>(full.frames.size()));
  const std::string msg = [&] {
    try {
      lockJoints(full, {"no_such_joint"}, q_ref);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(msg.find("no_such_joint"), std::string::npos) << msg;
  EXPECT_THROW(lockJoints(full, {"root_joint"}, q_ref), Error);
  EXPECT_THROW(lockJoints(full, {"arm_left_1_joint", "arm_left_1_joint"}, q_ref), Error);
  EXPECT_THROW(lockJoints(full, {}, VectorX::Zero(3)), Error);
}

}  // namespace
}  // namespace idmpc::test

namespace idmpc::test {
namespace {

// A robot file in a temporary folder beside a copy of Solo 12's URDF and SRDF.
class RobotFileErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("idmpc_robot_file_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    for (const char* f : {"solo12.urdf", "solo.srdf"}) {
      std::filesystem::copy_file(modelDirectory() + "/solo12/" + f, dir_ / f,
                                 std::filesystem::copy_options::overwrite_existing);
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string errorOf(const std::string& text, bool strict = false) {
    const std::string path = (dir_ / "robot.yaml").string();
    std::ofstream(path) << text;
    try {
      loadRobotFile(path, strict);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

const char* kSolo =
    "urdf: solo12.urdf\nsrdf: solo.srdf\nfeet:\n  - {frame: FL_FOOT, radius: 0.02}\n";

TEST_F(RobotFileErrors, EachBadEntryIsNamed) {
  EXPECT_EQ(errorOf(kSolo), "");
  auto has = [](const std::string& msg, const std::string& piece) {
    return msg.find(piece) != std::string::npos;
  };
  const std::string unknown = errorOf(std::string(kSolo) + "walking: fast\n");
  EXPECT_TRUE(has(unknown, "unknown key 'walking'") && has(unknown, "line 5")) << unknown;
  EXPECT_TRUE(has(errorOf("feet: []\n"), "no 'urdf'"));
  EXPECT_TRUE(has(errorOf("urdf: missing.urdf\n"), "missing.urdf"));
  const std::string frame = errorOf("urdf: solo12.urdf\nfeet:\n  - {frame: NO_FOOT, radius: 0.02}\n");
  EXPECT_TRUE(has(frame, "NO_FOOT") && has(frame, "line 3")) << frame;
  EXPECT_TRUE(has(errorOf("urdf: solo12.urdf\nfeet:\n  - {frame: FL_FOOT, radius: -1}\n"), "positive"));
  EXPECT_TRUE(has(errorOf("urdf: solo12.urdf\nfeet:\n  - {frame: FL_FOOT}\n"), "needs a 'radius'"));
  EXPECT_TRUE(has(errorOf("urdf: solo12.urdf\nfeet:\n  - {frame: FL_FOOT, kind: surface}\n"), "needs a 'sole'"));
  EXPECT_TRUE(has(errorOf(std::string(kSolo) + "effort_limits: {nope: 3}\n"), "'nope'"));
  EXPECT_TRUE(has(errorOf(std::string(kSolo) + "effort_limits: {FL_HAA: 010x}\n"), "'010x'"));
  EXPECT_TRUE(has(errorOf(std::string(kSolo) + "standing: sitting\n"), "sitting"));
  EXPECT_TRUE(has(errorOf(std::string(kSolo) + "standing: [0, 1]\n"), "nq = 19"));
  EXPECT_TRUE(has(errorOf(std::string(kSolo) + "locked: [nope]\n"), "'nope'"));
  EXPECT_TRUE(has(errorOf(std::string(kSolo) + "root: rolling\n"), "'rolling'"));
  EXPECT_TRUE(has(errorOf(""), "empty"));
  EXPECT_TRUE(has(errorOf("[1, 2]\n"), "must be a map"));
}

TEST_F(RobotFileErrors, OverridesAndStrict) {
  const std::string path = (dir_ / "robot.yaml").string();
  std::ofstream(path) << kSolo << "effort_limits: {FL_HAA: 1.5}\nstanding: straight_standing\n";
  const RobotDescription robot = loadRobotFile(path);
  const Model& m = robot.model;
  EXPECT_DOUBLE_EQ(m.effort_limit[m.joints[m.jointIndex("FL_HAA")].idx_v], 1.5);
  // The override keeps the rest of the joint's limits, a <safety_controller>'s soft range among
  // them (Solo's FL_HAA given one here).
  {
    std::string text;
    {
      std::ifstream in(dir_ / "solo12.urdf");
      text.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::string limit = "<limit effort=\"1000\" lower=\"-10\" upper=\"10\" velocity=\"1000\"/>";
    const size_t at = text.find(limit, text.find("<joint name=\"FL_HAA\""));
    ASSERT_NE(at, std::string::npos);
    text.insert(at + limit.size(), "<safety_controller soft_lower_limit=\"-2\" soft_upper_limit=\"3\" k_velocity=\"1\"/>");
    std::ofstream(dir_ / "soft.urdf") << text;
    std::ofstream(dir_ / "soft.yaml") << "urdf: soft.urdf\neffort_limits: {FL_HAA: 50}\n";
    const Model soft = loadRobotFile((dir_ / "soft.yaml").string()).model;
    const JointModel& j = soft.joints[soft.jointIndex("FL_HAA")];
    EXPECT_DOUBLE_EQ(soft.effort_limit[j.idx_v], 50.0);
    EXPECT_DOUBLE_EQ(soft.soft_lower_position_limit[j.idx_q], -2.0);
    EXPECT_DOUBLE_EQ(soft.soft_upper_position_limit[j.idx_q], 3.0);
    EXPECT_DOUBLE_EQ(soft.lower_position_limit[j.idx_q], -10.0);
    EXPECT_DOUBLE_EQ(soft.velocity_limit[j.idx_v], 1000.0);
  }
  EXPECT_NEAR(robot.q_standing[m.joints[m.jointIndex("FL_HAA")].idx_q], 0.0, 1e-12);  // not standing's 0.1
  // A file whose URDF warns loads, and refuses under strict.
  std::string urdf;
  {
    std::ifstream in(dir_ / "solo12.urdf");
    urdf.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t at = urdf.find("<mass value=\"");
  urdf.replace(at, std::string("<mass value=\"").size(), "<mass value=\"0.00001\" old=\"");
  std::ofstream(dir_ / "solo12.urdf") << urdf;
  EXPECT_EQ(errorOf(kSolo), "");
  EXPECT_NE(errorOf(kSolo, true).find("strict"), std::string::npos);
  EXPECT_NE(errorOf(std::string(kSolo) + "strict: true\n").find("strict"), std::string::npos);
}

}  // namespace
}  // namespace idmpc::test
