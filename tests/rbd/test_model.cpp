// The models the tests and examples use: the planar chain (against its closed-form
// kinematics), ANYmal (sizes, mass, the standing foot positions) and odd_joints (the
// merging of fixed joints, recomputed here from the URDF's numbers), and Model::describe().

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/model.hpp"
#include "support/random_state.hpp"

namespace idmpc {
namespace {

Vec3 frameOrigin(const Model& model, const VectorX& q, const std::string& frame) {
  Data data(model);
  forwardKinematics(model, data, q);
  return framePlacement(model, data, model.frameIndex(frame)).p;
}

Mat3 rotY(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }

// URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Vec3::UnitZ()) * Eigen::AngleAxisd(p, Vec3::UnitY()) *
          Eigen::AngleAxisd(r, Vec3::UnitX()))
      .toRotationMatrix();
}

// A symmetric inertia matrix from its six URDF entries.
Mat3 inertiaMatrix(double ixx, double ixy, double ixz, double iyy, double iyz, double izz) {
  Mat3 I;
  I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return I;
}

// The line of `text` that contains `key` ("" if none).
std::string lineWith(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(key) != std::string::npos) return line;
  }
  return "";
}

// ------------------------------------------------------------------ the chain

class ChainTest : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(ChainTest, SizesPassiveDofsAndMass) {
  const auto [n, p] = GetParam();
  const Model model = buildChain(n, p);
  EXPECT_EQ(model.nq, n);
  EXPECT_EQ(model.nv, n);
  EXPECT_EQ(model.nbodies, n + 1);
  EXPECT_FALSE(model.hasFreeFlyerRoot());
  EXPECT_EQ(model.npassive(), p);
  EXPECT_EQ(model.nactuated(), n - p);
  std::vector<int> passive, actuated;
  for (int k = 0; k < n; ++k) (k >= n - p ? passive : actuated).push_back(k);
  EXPECT_EQ(model.passive_dofs, passive);
  EXPECT_EQ(model.actuated_dofs, actuated);
  for (int k = 0; k < n; ++k) EXPECT_EQ(model.passive_v[k], k >= n - p) << k;
  EXPECT_NEAR(model.totalMass(), n * 1.0, 1e-12);
  for (int i = 1; i <= n; ++i) {
    EXPECT_EQ(model.parents[i], i - 1);
    EXPECT_EQ(model.joints[i].kind, JointKind::Revolute);
    EXPECT_EQ(model.joints[i].axis, Vec3::UnitY());
    EXPECT_EQ(model.joint_names[i], "joint" + std::to_string(i));
    EXPECT_EQ(model.body_names[i], "link" + std::to_string(i));
    // 1 kg, centre of mass at the middle of the 1 m link.
    EXPECT_NEAR(model.inertias[i].m, 1.0, 1e-15);
    EXPECT_LT((model.inertias[i].com() - Vec3(0.0, 0.0, 0.5)).norm(), 1e-15);
  }
  // A uniform 1 m x 0.1 m x 0.1 m box about its centre.
  const Mat3 Ic = model.inertias[1].inertiaAboutCom();
  EXPECT_NEAR(Ic(0, 0), (1.0 + 0.01) / 12.0, 1e-15);
  EXPECT_NEAR(Ic(1, 1), (1.0 + 0.01) / 12.0, 1e-15);
  EXPECT_NEAR(Ic(2, 2), 0.02 / 12.0, 1e-15);
  EXPECT_TRUE(model.hasFrame("tip"));
}

TEST_P(ChainTest, TipPointsUpAtZero) {
  const auto [n, p] = GetParam();
  const Model model = buildChain(n, p);
  const VectorX q = VectorX::Zero(n);
  EXPECT_LT((frameOrigin(model, q, "tip") - Vec3(0.0, 0.0, n)).norm(), 1e-12);
}

TEST_P(ChainTest, TipAtQuarterTurnOfFirstJoint) {
  // A rotation about +y by pi/2 takes +z to +x: the whole straight chain lies along +x.
  const auto [n, p] = GetParam();
  const Model model = buildChain(n, p);
  VectorX q = VectorX::Zero(n);
  q[0] = M_PI / 2.0;
  EXPECT_LT((frameOrigin(model, q, "tip") - Vec3(n, 0.0, 0.0)).norm(), 1e-12);
}

TEST_P(ChainTest, TipMatchesPlanarClosedForm) {
  // Link k points along (sin t_k, 0, cos t_k), t_k the sum of the first k angles.
  const auto [n, p] = GetParam();
  const Model model = buildChain(n, p);
  std::mt19937 rng(401 + n);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorX q = test::randomVector(n, rng, M_PI);
    Vec3 tip = Vec3::Zero();
    double angle = 0.0;
    for (int k = 0; k < n; ++k) {
      angle += q[k];
      tip += Vec3(std::sin(angle), 0.0, std::cos(angle));
    }
    Data data(model);
    forwardKinematics(model, data, q);
    const SE3 oMtip = framePlacement(model, data, model.frameIndex("tip"));
    EXPECT_LT((oMtip.p - tip).norm(), 1e-12 * n);
    EXPECT_LT((oMtip.R - rotY(angle)).cwiseAbs().maxCoeff(), 1e-12 * n);
  }
}

TEST_P(ChainTest, LoadModelNamesTheSameChain) {
  const auto [n, p] = GetParam();
  const Model a = buildChain(n, p);
  const Model b = loadModel("chain:" + std::to_string(n) + ":" + std::to_string(p));
  EXPECT_EQ(a.nv, b.nv);
  EXPECT_EQ(a.passive_dofs, b.passive_dofs);
  if (p == 0) {
    EXPECT_EQ(loadModel("chain:" + std::to_string(n)).npassive(), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes,
                         ChainTest,
                         ::testing::Values(std::make_pair(1, 0),
                                           std::make_pair(1, 1),
                                           std::make_pair(3, 1),
                                           std::make_pair(4, 0),
                                           std::make_pair(5, 2),
                                           std::make_pair(6, 6),
                                           std::make_pair(32, 0)),
                         [](const ::testing::TestParamInfo<std::pair<int, int>>& info) {
                           return "n" + std::to_string(info.param.first) + "_p" +
                                  std::to_string(info.param.second);
                         });

TEST(Arm, IsTheFourLinkChainWithAPassiveTip) {
  const Model arm = loadModel("arm");
  EXPECT_EQ(arm.nv, 4);
  ASSERT_EQ(arm.npassive(), 1);
  EXPECT_EQ(arm.passive_dofs[0], 3);
  EXPECT_EQ(arm.joint_names[4], "joint4");
}

// ------------------------------------------------------------------ ANYmal

class AnymalTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new Model(loadModel("anymal")); }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }

  // The standing keyframe of models/README.md.
  static VectorX standing() {
    const Model& m = *model_;
    VectorX q = neutralConfiguration(m);
    q.head<7>() << 0.0, 0.0, 0.48, 0.0, 0.0, 0.0, 1.0;
    const std::vector<std::pair<std::string, double>> joints = {
        {"LF_HAA", 0.0315},  {"LF_HFE", 0.4},  {"LF_KFE", -0.806},
        {"RF_HAA", -0.0315}, {"RF_HFE", 0.4},  {"RF_KFE", -0.806},
        {"LH_HAA", 0.0315},  {"LH_HFE", -0.4}, {"LH_KFE", 0.806},
        {"RH_HAA", -0.0315}, {"RH_HFE", -0.4}, {"RH_KFE", 0.806}};
    for (const auto& [name, value] : joints) q[m.joints[m.jointIndex(name)].idx_q] = value;
    return q;
  }

  static Model* model_;
};
Model* AnymalTest::model_ = nullptr;

TEST_F(AnymalTest, Sizes) {
  const Model& m = *model_;
  EXPECT_EQ(m.nq, 19);
  EXPECT_EQ(m.nv, 18);
  EXPECT_EQ(m.nbodies, 14);
  EXPECT_TRUE(m.hasFreeFlyerRoot());
  EXPECT_EQ(m.joints[1].nq, 7);
  EXPECT_EQ(m.joints[1].nv, 6);
  EXPECT_EQ(m.nactuated(), 12);
  EXPECT_EQ(m.npassive(), 6);
  EXPECT_EQ(m.passive_dofs, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  for (int k = 0; k < 12; ++k) EXPECT_EQ(m.actuated_dofs[k], 6 + k);
}

TEST_F(AnymalTest, TotalMass) { EXPECT_NEAR(model_->totalMass(), 30.421396462, 1e-9); }

TEST_F(AnymalTest, JointsAndFeet) {
  const Model& m = *model_;
  for (const std::string leg : {"LF", "RF", "LH", "RH"}) {
    for (const std::string j : {"_HAA", "_HFE", "_KFE"}) {
      ASSERT_TRUE(m.hasJoint(leg + j)) << leg + j;
      const JointModel& joint = m.joints[m.jointIndex(leg + j)];
      EXPECT_EQ(joint.kind, JointKind::Revolute);
      EXPECT_EQ(joint.axis, j == "_HAA" ? Vec3::UnitX() : Vec3::UnitY()) << leg + j;
      EXPECT_NEAR(m.upper_position_limit[joint.idx_q], 9.42, 1e-12);
      EXPECT_NEAR(m.effort_limit[joint.idx_v], 80.0, 1e-12);
      EXPECT_NEAR(m.velocity_limit[joint.idx_v], 15.0, 1e-12);
    }
    ASSERT_TRUE(m.hasFrame(leg + "_FOOT")) << leg;
    const Frame& foot = m.frames[m.frameIndex(leg + "_FOOT")];
    EXPECT_EQ(foot.kind, FrameKind::Body);
    EXPECT_EQ(foot.body, m.jointIndex(leg + "_KFE"));  // merged into the shank
  }
}

TEST_F(AnymalTest, StandingFootPositions) {
  const Vec3 lf(0.461889931391, 0.261239029598, -0.00157102768993);
  const VectorX q = standing();
  const Model& m = *model_;
  EXPECT_LT((frameOrigin(m, q, "LF_FOOT") - lf).norm(), 1e-9);
  EXPECT_LT((frameOrigin(m, q, "RF_FOOT") - Vec3(lf.x(), -lf.y(), lf.z())).norm(), 1e-9);
  EXPECT_LT((frameOrigin(m, q, "LH_FOOT") - Vec3(-lf.x(), lf.y(), lf.z())).norm(), 1e-9);
  EXPECT_LT((frameOrigin(m, q, "RH_FOOT") - Vec3(-lf.x(), -lf.y(), lf.z())).norm(), 1e-9);
  // The base frame is where the free-flyer puts it.
  EXPECT_LT((frameOrigin(m, q, "base") - Vec3(0.0, 0.0, 0.48)).norm(), 1e-15);
}

TEST_F(AnymalTest, FeetMoveRigidlyWithTheBase) {
  // Moving the base by a placement moves every foot by the same placement.
  const Model& m = *model_;
  VectorX q = standing();
  const Vec3 lf0 = frameOrigin(m, q, "LF_FOOT");
  const Eigen::AngleAxisd turn(0.7, Vec3(0.2, -0.3, 0.9).normalized());
  const Vec3 shift(0.4, -1.1, 0.25);
  const Quat quat(turn);
  q.head<3>() = turn.toRotationMatrix() * Vec3(0.0, 0.0, 0.48) + shift;
  q.segment<4>(3) << quat.x(), quat.y(), quat.z(), quat.w();
  EXPECT_LT((frameOrigin(m, q, "LF_FOOT") - (turn.toRotationMatrix() * lf0 + shift)).norm(), 1e-12);
}

TEST_F(AnymalTest, DescribeMentionsSizesPassiveJointsAndFrames) {
  const Model& m = *model_;
  const std::string text = m.describe();
  EXPECT_NE(text.find("nq"), std::string::npos) << text;
  EXPECT_NE(text.find("19"), std::string::npos) << text;
  EXPECT_NE(text.find("nv"), std::string::npos) << text;
  const std::string passive = lineWith(text, "passive joints");
  EXPECT_NE(passive.find("root_joint"), std::string::npos) << text;
  EXPECT_EQ(passive.find("LF_HAA"), std::string::npos) << passive;
  for (const Frame& f : m.frames) EXPECT_NE(text.find(f.name), std::string::npos) << f.name;
}

// ------------------------------------------------------------------ odd_joints

TEST(OddJoints, TreeInFileOrder) {
  const Model m = loadModel("odd");
  EXPECT_EQ(m.nq, 7);
  EXPECT_EQ(m.nv, 7);
  EXPECT_FALSE(m.hasFreeFlyerRoot());
  const std::vector<std::string> order = {"slide_z", "tilt_a",   "wrist",  "yaw_b",
                                          "pitch_b2", "pitch_b1", "roll_b1"};
  for (size_t k = 0; k < order.size(); ++k) EXPECT_EQ(m.jointIndex(order[k]), int(k) + 1);
  EXPECT_EQ(m.parents, (std::vector<int>{-1, 0, 1, 2, 0, 4, 4, 6}));
  EXPECT_EQ(m.joints[m.jointIndex("slide_z")].kind, JointKind::Prismatic);
  EXPECT_LT((m.joints[m.jointIndex("tilt_a")].axis - Vec3(0.6, 0.0, 0.8)).norm(), 1e-15);
  EXPECT_LT((m.joints[m.jointIndex("pitch_b2")].axis - Vec3(0.0, -1.0, 0.0)).norm(), 1e-15);
  // Limits: the prismatic range, and none on the continuous joint.
  const int slide = m.joints[m.jointIndex("slide_z")].idx_q;
  EXPECT_DOUBLE_EQ(m.lower_position_limit[slide], -0.5);
  EXPECT_DOUBLE_EQ(m.upper_position_limit[slide], 0.5);
  const int yaw = m.joints[m.jointIndex("yaw_b")].idx_q;
  EXPECT_TRUE(std::isinf(m.upper_position_limit[yaw]));
  EXPECT_TRUE(std::isinf(m.lower_position_limit[yaw]));
  EXPECT_EQ(m.npassive(), 0);
}

TEST(OddJoints, ToolFrameIsFixedOnHand) {
  const Model m = loadModel("odd");
  ASSERT_TRUE(m.hasFrame("tool_frame"));
  const Frame& tool = m.frames[m.frameIndex("tool_frame")];
  EXPECT_EQ(tool.kind, FrameKind::Body);
  EXPECT_EQ(m.body_names[tool.body], "hand");
  EXPECT_EQ(tool.body, m.jointIndex("wrist"));
  // hand_to_tool: xyz 0 0 0.12, rpy 0.1 -0.2 0.3.
  EXPECT_LT((tool.placement.p - Vec3(0.0, 0.0, 0.12)).norm(), 1e-15);
  EXPECT_LT((tool.placement.R - rpy(0.1, -0.2, 0.3)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(OddJoints, MassiveFixedChildrenAreMerged) {
  const Model m = loadModel("odd");
  // weight (0.5 kg) into arm_a1 (0.8 kg).
  ASSERT_TRUE(m.hasFrame("weight"));
  const int arm = m.jointIndex("tilt_a");
  EXPECT_EQ(m.body_names[arm], "arm_a1");
  EXPECT_EQ(m.frames[m.frameIndex("weight")].body, arm);
  EXPECT_EQ(m.frames[m.frameIndex("weight")].kind, FrameKind::Body);
  EXPECT_NEAR(m.inertias[arm].m, 1.3, 1e-14);
  // mount (0.4 kg) into column (1.2 kg).
  EXPECT_NEAR(m.inertias[m.jointIndex("yaw_b")].m, 1.6, 1e-14);
  // The root (2 kg) is welded to the world: it carries no dynamics.
  EXPECT_NEAR(m.totalMass(), 1.0 + 0.8 + 0.5 + 0.3 + 1.2 + 0.4 + 0.4 + 0.6 + 0.2, 1e-13);
}

TEST(OddJoints, MergedInertiaMatchesParallelAxisTheorem) {
  // arm_a1 + weight, recomputed from the URDF's numbers: each part's centre of mass and
  // rotational inertia in arm_a1's frame, then the combined centre and the parallel-axis sum.
  const Model m = loadModel("odd");
  struct Part {
    double mass;
    Vec3 com;
    Mat3 Ic;
  };
  const Mat3 R_arm = rpy(0.0, 0.4, -0.2);
  const Part arm{0.8, Vec3(0.15, 0.01, 0.0),
                 R_arm * inertiaMatrix(0.001, 0.0, 0.0001, 0.008, 0.0, 0.0085) * R_arm.transpose()};
  const Mat3 R_joint = rpy(0.5, 0.2, -0.3);  // arm_a1_to_weight
  const Vec3 p_joint(0.3, 0.0, 0.0);
  const Mat3 R_weight = R_joint * rpy(0.3, 0.0, 0.1);  // weight's inertial frame in arm_a1
  const Part weight{0.5, p_joint + R_joint * Vec3(0.02, 0.0, -0.01),
                    R_weight * inertiaMatrix(0.0006, 0.00005, -0.00003, 0.0005, 0.00002, 0.0004) *
                        R_weight.transpose()};
  const double mass = arm.mass + weight.mass;
  const Vec3 com = (arm.mass * arm.com + weight.mass * weight.com) / mass;
  Mat3 Ic = Mat3::Zero();
  for (const Part& part : {arm, weight}) {
    const Vec3 d = part.com - com;
    Ic += part.Ic + part.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  const Inertia& Y = m.inertias[m.jointIndex("tilt_a")];
  EXPECT_NEAR(Y.m, mass, 1e-14);
  EXPECT_LT((Y.com() - com).norm(), 1e-14);
  EXPECT_LT((Y.inertiaAboutCom() - Ic).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(OddJoints, JointBelowFixedChildIsPlacedThroughIt) {
  // pitch_b2 hangs from mount, which is fixed to column: its placement in column's frame is
  // column_to_mount * mount_to_pitch_b2.
  const Model m = loadModel("odd");
  const Mat3 R_mount = rpy(0.0, 0.3, 0.5);
  const Vec3 p_mount(0.03, -0.04, 0.18);
  const SE3& placement = m.joint_placements[m.jointIndex("pitch_b2")];
  EXPECT_LT((placement.p - (p_mount + R_mount * Vec3(0.05, 0.0, 0.02))).norm(), 1e-15);
  EXPECT_LT((placement.R - R_mount * rpy(0.0, 0.3, 0.0)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(m.parents[m.jointIndex("pitch_b2")], m.jointIndex("yaw_b"));
  EXPECT_EQ(m.frames[m.frameIndex("mount")].body, m.jointIndex("yaw_b"));
}

TEST(OddJoints, DescribeMentionsSizesAndFrames) {
  const Model m = loadModel("odd");
  const std::string text = m.describe();
  EXPECT_NE(text.find("nq"), std::string::npos) << text;
  EXPECT_NE(lineWith(text, "passive joints").find("none"), std::string::npos) << text;
  for (const std::string name : {"tool_frame", "weight", "mount", "hand_to_tool"}) {
    EXPECT_NE(text.find(name), std::string::npos) << name;
  }
}

TEST(Describe, ArmListsItsPassiveJoint) {
  const Model arm = loadModel("arm");
  const std::string text = arm.describe();
  EXPECT_NE(text.find("nq"), std::string::npos) << text;
  const std::string passive = lineWith(text, "passive joints");
  EXPECT_NE(passive.find("joint4"), std::string::npos) << text;
  EXPECT_EQ(passive.find("joint1"), std::string::npos) << text;
  EXPECT_NE(text.find("tip"), std::string::npos) << text;
}

}  // namespace
}  // namespace idmpc

namespace idmpc {
namespace {

// The chain builder's limits (docs/conventions.md, "Models and URDF"): free joints, 10 rad/s,
// and twice the torque that holds the links after a joint horizontal.
TEST(ChainLimits, EffortHoldsTheLinksBeyond) {
  const Model m = buildChain(4, 1);
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(std::isinf(m.lower_position_limit[k]) && std::isinf(m.upper_position_limit[k]));
    EXPECT_DOUBLE_EQ(m.velocity_limit[k], 10.0);
    const double links = 4 - k;
    // Holding the links beyond joint k + 1 horizontal: sum of m g (j + 1/2) l = m g l links^2 / 2.
    EXPECT_NEAR(m.effort_limit[k], 2.0 * 9.81 * links * links / 2.0, 1e-12);
  }
  EXPECT_NE(m.describe().find("limits: q none, |v| <= 10, |u| <= 156.96"), std::string::npos) << m.describe();
}

TEST(ChainLimits, BadLimitsNameTheJoint) {
  Model m = buildChain(2, 0);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(m.setLimits("joint1", 1.0, -1.0, 1.0, 1.0), Error);
  EXPECT_THROW(m.setLimits("joint1", -1.0, 1.0, -1.0, 1.0), Error);
  EXPECT_THROW(m.setLimits("joint1", -1.0, 1.0, 1.0, -5.0), Error);
  EXPECT_THROW(m.setLimits("joint1", -1.0, 1.0, 1.0, std::nan("")), Error);
  EXPECT_THROW(m.setLimits("nope", -1.0, 1.0, 1.0, 1.0), Error);
  m.setLimits("joint1", -1.0, 1.0, 2.0, 3.0);
  EXPECT_THROW(m.setSoftLimits("joint1", -2.0, 0.5), Error);
  EXPECT_THROW(m.setSoftLimits("joint1", 0.5, 0.2), Error);
  m.setSoftLimits("joint1", -0.5, 0.5);
  EXPECT_DOUBLE_EQ(m.soft_lower_position_limit[0], -0.5);
  m.setLimits("joint2", -inf, inf, inf, inf);
  try {
    m.setLimits("joint1", -1.0, 1.0, 1.0, -5.0);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("joint1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("effort"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace idmpc
