// Every bad input of the model loaders throws idmpc::Error whose message names the
// offending element and its value. Each case is a small URDF text; one case writes a file.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/urdf.hpp"

namespace idmpc {
namespace {

// Runs f, which must throw idmpc::Error, and returns the message ("" and a failure if not).
std::string errorMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a std::exception that is not idmpc::Error: " << e.what();
    return "";
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

bool contains(const std::string& text, const std::string& piece) {
  return text.find(piece) != std::string::npos;
}

#define EXPECT_MESSAGE_HAS(message, piece)                                             \
  EXPECT_TRUE(contains((message), (piece))) << "message: \"" << (message) << "\"\n" \
                                            << "lacks: \"" << (piece) << "\""

// Pieces of URDF text.
std::string link(const std::string& name, double mass = 1.0) {
  return "  <link name=\"" + name + "\">\n    <inertial>\n      <mass value=\"" +
         std::to_string(mass) +
         "\"/>\n      <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" "
         "izz=\"0.01\"/>\n    </inertial>\n  </link>\n";
}
std::string emptyLink(const std::string& name) { return "  <link name=\"" + name + "\"/>\n"; }
std::string joint(const std::string& name,
                  const std::string& type,
                  const std::string& parent,
                  const std::string& child,
                  const std::string& extra = "") {
  return "  <joint name=\"" + name + "\" type=\"" + type + "\">\n    <parent link=\"" + parent +
         "\"/>\n    <child link=\"" + child + "\"/>\n    <origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>\n" +
         (type == "fixed" ? std::string() : "    <axis xyz=\"0 0 1\"/>\n") +
         // urdfdom requires limits on revolute and prismatic joints.
         (type == "revolute" || type == "prismatic"
              ? "    <limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/>\n"
              : std::string()) +
         extra + "  </joint>\n";
}
std::string robot(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"test_robot\">\n" + body + "</robot>\n";
}

Model load(const std::string& xml, const UrdfOptions& options = {}) {
  return loadUrdfFromString(xml, options, "test.urdf");
}

// ------------------------------------------------------------------ files and XML

TEST(UrdfErrors, MissingFileNamesThePath) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "idmpc_no_such_dir_4711" / "robot.urdf").string();
  const std::string msg = errorMessage([&] { loadUrdf(path); });
  EXPECT_MESSAGE_HAS(msg, path);
}

TEST(UrdfErrors, MalformedXmlNamesTheLine) {
  // Line 4 holds an attribute with no name.
  const std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<robot name=\"r\">\n"
      "  <link name=\"base\"/>\n"
      "  <link name=\"arm\" =\"oops\"/>\n"
      "</robot>\n";
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "malformed");
  EXPECT_MESSAGE_HAS(msg, "line 4");
  EXPECT_MESSAGE_HAS(msg, "test.urdf");  // the source
}

TEST(UrdfErrors, MalformedXmlUnclosedElement) {
  const std::string xml = "<robot name=\"r\">\n  <link name=\"base\">\n";
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "malformed");
  EXPECT_MESSAGE_HAS(msg, "line");
}

TEST(UrdfErrors, NoRobotElement) {
  const std::string xml = "<?xml version=\"1.0\"?>\n<model name=\"r\">\n" + link("base") +
                          "</model>\n";
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "<robot>");
}

// ------------------------------------------------------------------ tree structure

TEST(UrdfErrors, TwoLinkLoopHasNoRoot) {
  // Each link is the other's child: every link has a parent, so there is no root.
  const std::string xml = robot(link("link_alpha") + link("link_beta") +
                                joint("j_ab", "revolute", "link_alpha", "link_beta") +
                                joint("j_ba", "revolute", "link_beta", "link_alpha"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_TRUE(contains(msg, "loop") || contains(msg, "no root")) << msg;
  EXPECT_MESSAGE_HAS(msg, "link_alpha");
  EXPECT_MESSAGE_HAS(msg, "link_beta");
}

TEST(UrdfErrors, ThreeLinkLoopBesideAValidRoot) {
  // 'base' is a valid root with a child; the three links ring_x -> ring_y -> ring_z -> ring_x
  // form a cycle of their own (each with exactly one parent joint).
  const std::string xml =
      robot(link("base") + link("arm") + link("ring_x") + link("ring_y") + link("ring_z") +
            joint("base_arm", "revolute", "base", "arm") +
            joint("j_xy", "revolute", "ring_x", "ring_y") +
            joint("j_yz", "revolute", "ring_y", "ring_z") +
            joint("j_zx", "revolute", "ring_z", "ring_x"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "loop");
  EXPECT_MESSAGE_HAS(msg, "ring_x");
  EXPECT_MESSAGE_HAS(msg, "ring_y");
  EXPECT_MESSAGE_HAS(msg, "ring_z");
  EXPECT_FALSE(contains(msg, "'arm'")) << msg;  // the valid branch is not blamed
}

TEST(UrdfErrors, LoopHangingUnderTheRootIsTwoParents) {
  // base -> ring_x, and ring_x -> ring_y -> ring_z -> ring_x: ring_x has two parent joints.
  const std::string xml =
      robot(link("base") + link("ring_x") + link("ring_y") + link("ring_z") +
            joint("base_to_x", "revolute", "base", "ring_x") +
            joint("j_xy", "revolute", "ring_x", "ring_y") +
            joint("j_yz", "revolute", "ring_y", "ring_z") +
            joint("j_zx", "revolute", "ring_z", "ring_x"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "two parent");
  EXPECT_MESSAGE_HAS(msg, "ring_x");
  EXPECT_MESSAGE_HAS(msg, "base_to_x");
  EXPECT_MESSAGE_HAS(msg, "j_zx");
}

TEST(UrdfErrors, LinkWithTwoParents) {
  // A diamond: base -> left -> tip and base -> right -> tip.
  const std::string xml = robot(
      link("base") + link("left") + link("right") + link("tip") +
      joint("base_left", "revolute", "base", "left") +
      joint("base_right", "revolute", "base", "right") +
      joint("left_tip", "revolute", "left", "tip") + joint("right_tip", "revolute", "right", "tip"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "two parent");
  EXPECT_MESSAGE_HAS(msg, "'tip'");
  EXPECT_MESSAGE_HAS(msg, "left_tip");
  EXPECT_MESSAGE_HAS(msg, "right_tip");
}

TEST(UrdfErrors, SeveralRoots) {
  const std::string xml = robot(link("first_root") + link("child") + link("second_root") +
                                joint("j", "revolute", "first_root", "child"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "root");
  EXPECT_MESSAGE_HAS(msg, "first_root");
  EXPECT_MESSAGE_HAS(msg, "second_root");
  EXPECT_FALSE(contains(msg, "'child'")) << msg;
}

TEST(UrdfErrors, JointNamesUnknownChildLink) {
  const std::string xml = robot(link("base") + joint("to_ghost", "revolute", "base", "ghost_link"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "to_ghost");
  EXPECT_MESSAGE_HAS(msg, "ghost_link");
  EXPECT_MESSAGE_HAS(msg, "child");
}

TEST(UrdfErrors, JointNamesUnknownParentLink) {
  const std::string xml =
      robot(link("base") + link("arm") + joint("from_ghost", "revolute", "ghost_parent", "arm"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "from_ghost");
  EXPECT_MESSAGE_HAS(msg, "ghost_parent");
}

// ------------------------------------------------------------------ joint types

TEST(UrdfErrors, UnknownJointType) {
  const std::string xml = robot(link("base") + link("arm") + joint("elbow", "hinge", "base", "arm"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "'elbow'");
  EXPECT_MESSAGE_HAS(msg, "'hinge'");
}

TEST(UrdfErrors, UnsupportedJointTypesInsideTheTree) {
  for (const std::string type : {"floating", "planar"}) {
    SCOPED_TRACE(type);
    const std::string name = "odd_" + type + "_joint";
    const std::string xml = robot(link("base") + link("arm") + joint(name, type, "base", "arm"));
    const std::string msg = errorMessage([&] { load(xml); });
    EXPECT_MESSAGE_HAS(msg, "'" + name + "'");
    EXPECT_MESSAGE_HAS(msg, "'" + type + "'");
  }
}

// ------------------------------------------------------------------ inertias

TEST(UrdfErrors, NegativeMassNamesLinkAndValue) {
  const std::string xml =
      robot(link("base") + link("heavy_link", -2.5) + joint("j", "revolute", "base", "heavy_link"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "heavy_link");
  EXPECT_MESSAGE_HAS(msg, "-2.5");
  EXPECT_MESSAGE_HAS(msg, "mass");
}

TEST(UrdfErrors, NonPositiveDefiniteInertiaOnMovingBody) {
  // Eigenvalues of diag(0.1, 0.1, -0.05): one negative.
  const std::string bad_link =
      "  <link name=\"wobbly_link\">\n    <inertial>\n      <mass value=\"1.5\"/>\n"
      "      <inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"-0.05\"/>\n"
      "    </inertial>\n  </link>\n";
  const std::string xml =
      robot(link("base") + bad_link + joint("j", "revolute", "base", "wobbly_link"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "wobbly_link");
  EXPECT_MESSAGE_HAS(msg, "positive semi-definite");
}

TEST(UrdfErrors, SingularInertiaWithMass) {
  // A positive mass with a zero rotational inertia: only positive semi-definite.
  const std::string bad_link =
      "  <link name=\"point_link\">\n    <inertial>\n      <mass value=\"1.0\"/>\n"
      "      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>\n"
      "    </inertial>\n  </link>\n";
  const std::string xml =
      robot(link("base") + bad_link + joint("j", "revolute", "base", "point_link"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "point_link");
}

TEST(UrdfErrors, MasslessMovingSubtree) {
  // A revolute joint whose child has no inertial and no children: M would be singular.
  const std::string xml =
      robot(link("base") + emptyLink("ghost_body") + joint("spin", "revolute", "base", "ghost_body"));
  const std::string msg = errorMessage([&] { load(xml); });
  EXPECT_MESSAGE_HAS(msg, "ghost_body");
  EXPECT_MESSAGE_HAS(msg, "spin");
  EXPECT_MESSAGE_HAS(msg, "mass");
}

TEST(UrdfErrors, MasslessBodyWithMassiveChildIsAccepted) {
  // The counterpart of the case above: a massless moving link whose subtree carries mass.
  const std::string xml = robot(link("base") + emptyLink("carrier") + link("payload") +
                                joint("spin", "revolute", "base", "carrier") +
                                joint("lift", "prismatic", "carrier", "payload"));
  const Model model = load(xml);
  EXPECT_EQ(model.nv, 2);
}

// ------------------------------------------------------------------ names and options

TEST(UrdfErrors, PassiveJointThatDoesNotExist) {
  const std::string xml = robot(link("base") + link("arm") + joint("shoulder", "revolute", "base", "arm"));
  UrdfOptions options;
  options.passive_joints = {"no_such_elbow"};
  const std::string msg = errorMessage([&] { load(xml, options); });
  EXPECT_MESSAGE_HAS(msg, "no_such_elbow");
  // With the right name it loads, and the joint is passive.
  options.passive_joints = {"shoulder"};
  const Model model = load(xml, options);
  ASSERT_EQ(model.npassive(), 1);
  EXPECT_EQ(model.passive_dofs[0], model.joints[model.jointIndex("shoulder")].idx_v);
}

TEST(UrdfErrors, PassiveFixedJointIsNotAMovingJoint) {
  const std::string xml = robot(link("base") + link("arm") + link("tool") +
                                joint("shoulder", "revolute", "base", "arm") +
                                joint("arm_to_tool", "fixed", "arm", "tool"));
  UrdfOptions options;
  options.passive_joints = {"arm_to_tool"};
  const std::string msg = errorMessage([&] { load(xml, options); });
  EXPECT_MESSAGE_HAS(msg, "arm_to_tool");
}

TEST(ModelErrors, UnknownFrameNamesIt) {
  const Model model = loadModel("odd");  // loaded from a URDF file
  const std::string msg = errorMessage([&] { model.frameIndex("nope"); });
  EXPECT_MESSAGE_HAS(msg, "'nope'");
  EXPECT_FALSE(model.hasFrame("nope"));
}

TEST(ModelErrors, UnknownJointNamesIt) {
  const Model model = loadModel("odd");
  const std::string msg = errorMessage([&] { model.jointIndex("nope_joint"); });
  EXPECT_MESSAGE_HAS(msg, "'nope_joint'");
  EXPECT_FALSE(model.hasJoint("nope_joint"));
  // A fixed joint is a frame, not a moving joint.
  EXPECT_THROW(model.jointIndex("hand_to_tool"), Error);
}

TEST(ModelErrors, LoadModelBadChainSpec) {
  const std::string msg = errorMessage([] { loadModel("chain:x"); });
  EXPECT_MESSAGE_HAS(msg, "chain:x");
  EXPECT_MESSAGE_HAS(msg, "'x'");
  EXPECT_MESSAGE_HAS(errorMessage([] { loadModel("chain:3:1:2"); }), "chain:3:1:2");
  EXPECT_MESSAGE_HAS(errorMessage([] { loadModel("chain:"); }), "chain:");
  EXPECT_MESSAGE_HAS(errorMessage([] { loadModel("chain:3x"); }), "3x");
}

TEST(ModelErrors, LoadModelUnknownName) {
  const std::string msg = errorMessage([] { loadModel("banana"); });
  EXPECT_MESSAGE_HAS(msg, "'banana'");
}

TEST(ModelErrors, BuildChainBadSizes) {
  const std::string zero = errorMessage([] { buildChain(0); });
  EXPECT_MESSAGE_HAS(zero, "got 0");
  const std::string negative = errorMessage([] { buildChain(-3); });
  EXPECT_MESSAGE_HAS(negative, "-3");
  const std::string too_many = errorMessage([] { buildChain(4, 5); });
  EXPECT_MESSAGE_HAS(too_many, "5");
  EXPECT_MESSAGE_HAS(too_many, "passive");
  EXPECT_MESSAGE_HAS(errorMessage([] { buildChain(4, -1); }), "-1");
  // And through loadModel.
  EXPECT_MESSAGE_HAS(errorMessage([] { loadModel("chain:4:5"); }), "5");
}

// ------------------------------------------------------------------ a valid file

// base (fixed to the world, 3 kg)
//  `- shoulder revolute -> upper (1 kg, com 0.2 along x)
//      |- upper_to_tool fixed, at (0.5, 0, 0) -> tool (0.5 kg, com 0.1 along the tool's x)
//      `- slide prismatic -> lower (2 kg)
//          `- lower_to_tip fixed -> tip (massless)
const char* kValidUrdf = R"(<?xml version="1.0"?>
<robot name="small">
  <link name="base">
    <inertial><mass value="3.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="2.0" effort="10" velocity="3"/>
    <safety_controller soft_lower_limit="-0.8" soft_upper_limit="1.5" k_position="10" k_velocity="1"/>
  </joint>
  <link name="upper">
    <inertial><origin xyz="0.2 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <joint name="upper_to_tool" type="fixed">
    <parent link="upper"/><child link="tool"/>
    <origin xyz="0.5 0 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="tool">
    <inertial><origin xyz="0.1 0 0" rpy="0 0 0"/><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="upper"/><child link="lower"/>
    <origin xyz="0.6 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.4" effort="50" velocity="1"/>
  </joint>
  <link name="lower">
    <inertial><mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <joint name="lower_to_tip" type="fixed">
    <parent link="lower"/><child link="tip"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
)";

TEST(UrdfValid, SmallRobotLoads) {
  const Model model = load(kValidUrdf);
  EXPECT_EQ(model.nq, 2);
  EXPECT_EQ(model.nv, 2);
  EXPECT_EQ(model.nbodies, 3);
  EXPECT_FALSE(model.hasFreeFlyerRoot());
  EXPECT_EQ(model.jointIndex("shoulder"), 1);
  EXPECT_EQ(model.jointIndex("slide"), 2);
  EXPECT_EQ(model.joints[1].kind, JointKind::Revolute);
  EXPECT_EQ(model.joints[2].kind, JointKind::Prismatic);
  EXPECT_EQ(model.joints[1].axis, Vec3::UnitY());
  EXPECT_EQ(model.parents[2], 1);
  EXPECT_DOUBLE_EQ(model.lower_position_limit[0], -1.0);
  EXPECT_DOUBLE_EQ(model.upper_position_limit[0], 2.0);
  EXPECT_DOUBLE_EQ(model.lower_position_limit[1], -0.1);
  EXPECT_DOUBLE_EQ(model.upper_position_limit[1], 0.4);
  EXPECT_DOUBLE_EQ(model.velocity_limit[0], 3.0);
  EXPECT_DOUBLE_EQ(model.effort_limit[1], 50.0);
  // The shoulder's <safety_controller>; the slide has none, its soft range is its range.
  EXPECT_DOUBLE_EQ(model.soft_lower_position_limit[0], -0.8);
  EXPECT_DOUBLE_EQ(model.soft_upper_position_limit[0], 1.5);
  EXPECT_DOUBLE_EQ(model.soft_lower_position_limit[1], -0.1);
  EXPECT_DOUBLE_EQ(model.soft_upper_position_limit[1], 0.4);
  const std::string text = model.describe();
  EXPECT_MESSAGE_HAS(text, "limits: q [-1, 2] (soft [-0.8, 1.5]), |v| <= 3, |u| <= 10");
  EXPECT_MESSAGE_HAS(text, "limits: q [-0.1, 0.4], |v| <= 1, |u| <= 50");
  EXPECT_EQ(model.npassive(), 0);
  // Every link and joint is a frame, on the right body.
  for (const std::string name : {"base", "shoulder", "upper", "upper_to_tool", "tool", "slide",
                                  "lower", "lower_to_tip", "tip"}) {
    EXPECT_TRUE(model.hasFrame(name)) << name;
  }
  const Frame& tool = model.frames[model.frameIndex("tool")];
  EXPECT_EQ(tool.kind, FrameKind::Body);  // a link, merged
  EXPECT_EQ(model.frames[model.frameIndex("upper_to_tool")].kind, FrameKind::Fixed);
  EXPECT_EQ(tool.body, model.jointIndex("shoulder"));
  EXPECT_LT((tool.placement.p - Vec3(0.5, 0.0, 0.0)).norm(), 1e-15);
  EXPECT_LT((tool.placement.R * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);  // yaw 90 deg
  const Frame& tip = model.frames[model.frameIndex("tip")];
  EXPECT_EQ(tip.body, model.jointIndex("slide"));
  EXPECT_EQ(model.frames[model.frameIndex("base")].body, 0);
  EXPECT_EQ(model.frames[model.frameIndex("slide")].kind, FrameKind::Joint);
  EXPECT_EQ(model.frames[model.frameIndex("lower")].kind, FrameKind::Body);
  // The slide joint frame sits 0.6 along upper's x (no rotation).
  EXPECT_LT((model.joint_placements[2].p - Vec3(0.6, 0.0, 0.0)).norm(), 1e-15);
  EXPECT_LT((model.joint_placements[1].p - Vec3(0.0, 0.0, 0.3)).norm(), 1e-15);
}

TEST(UrdfValid, FixedJointMergingPreservesMass) {
  // Fixed base: the base is welded to the world and carries no dynamics.
  const Model fixed = load(kValidUrdf);
  EXPECT_NEAR(fixed.totalMass(), 1.0 + 0.5 + 2.0, 1e-14);
  const Inertia& upper = fixed.inertias[fixed.jointIndex("shoulder")];
  EXPECT_NEAR(upper.m, 1.5, 1e-14);  // upper + tool
  // The merged centre of mass: upper's at (0.2, 0, 0), tool's at (0.5, 0, 0) + Rz(90) (0.1, 0, 0)
  // = (0.5, 0.1, 0).
  const Vec3 com = (1.0 * Vec3(0.2, 0.0, 0.0) + 0.5 * Vec3(0.5, 0.1, 0.0)) / 1.5;
  EXPECT_LT((upper.com() - com).norm(), 1e-14);
  EXPECT_NEAR(fixed.inertias[fixed.jointIndex("slide")].m, 2.0, 1e-14);

  // Free-flyer root: the base becomes a moving body and every link's mass counts.
  UrdfOptions options;
  options.root = RootJoint::FreeFlyer;
  const Model floating = load(kValidUrdf, options);
  EXPECT_EQ(floating.nq, 9);
  EXPECT_EQ(floating.nv, 8);
  EXPECT_TRUE(floating.hasFreeFlyerRoot());
  EXPECT_EQ(floating.npassive(), 6);
  EXPECT_NEAR(floating.totalMass(), 3.0 + 1.0 + 0.5 + 2.0, 1e-14);
}

TEST(UrdfValid, FileAndStringLoadTheSame) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "idmpc_test_urdf_errors_small.urdf";
  {
    std::ofstream out(path);
    out << kValidUrdf;
  }
  const Model from_file = loadUrdf(path.string());
  const Model from_string = load(kValidUrdf);
  std::filesystem::remove(path);
  EXPECT_EQ(from_file.nq, from_string.nq);
  EXPECT_EQ(from_file.frames.size(), from_string.frames.size());
  EXPECT_EQ(from_file.totalMass(), from_string.totalMass());
  // A broken file's message names the file path as its source.
  const std::filesystem::path bad =
      std::filesystem::temp_directory_path() / "idmpc_test_urdf_errors_bad.urdf";
  {
    std::ofstream out(bad);
    out << robot(link("base") + link("arm") + joint("elbow", "hinge", "base", "arm"));
  }
  const std::string msg = errorMessage([&] { loadUrdf(bad.string()); });
  std::filesystem::remove(bad);
  EXPECT_MESSAGE_HAS(msg, bad.string());
  EXPECT_MESSAGE_HAS(msg, "'hinge'");
}

}  // namespace
}  // namespace idmpc

namespace idmpc {
namespace {

// ------------------------------------------------------------------ hostile inputs, by table

std::string inertialLink(const std::string& name, const std::string& mass,
                         const std::string& inertia, const std::string& origin = "") {
  return "  <link name=\"" + name + "\">\n    <inertial>\n" + origin + "      <mass value=\"" +
         mass + "\"/>\n      <inertia " + inertia + "/>\n    </inertial>\n  </link>\n";
}
const std::string kUnit = "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"";

std::string repeat(const std::string& piece, int times) {
  std::string out;
  out.reserve(piece.size() * static_cast<size_t>(times));
  for (int k = 0; k < times; ++k) out += piece;
  return out;
}

struct BadUrdf {
  std::string name, xml;
  std::vector<std::string> pieces;  // the message must name each
};

std::vector<BadUrdf> badUrdfs() {
  const std::string base = link("base");
  auto arm = [&](const std::string& child_link, const std::string& type = "revolute",
                 const std::string& extra = "") {
    return robot(base + child_link + joint("j1", type, "base", "arm", extra));
  };
  return {
      {"comma_mass", arm(inertialLink("arm", "2,5", kUnit)), {"arm", "mass", "2,5"}},
      {"nan_mass", arm(inertialLink("arm", "nan", kUnit)), {"arm", "mass", "nan"}},
      {"text_mass", arm(inertialLink("arm", "abc", kUnit)), {"arm", "mass", "abc"}},
      {"nan_inertia",
       arm(inertialLink("arm", "1", "ixx=\"nan\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"")),
       {"arm", "ixx", "nan"}},
      {"nan_com", arm(inertialLink("arm", "1", kUnit, "      <origin xyz=\"nan 0 0\"/>\n")),
       {"arm", "origin xyz", "nan 0 0"}},
      {"limit_lower_above_upper",
       robot(base + link("arm") +
             "  <joint name=\"j1\" type=\"revolute\">\n    <parent link=\"base\"/>\n"
             "    <child link=\"arm\"/>\n    <axis xyz=\"0 0 1\"/>\n"
             "    <limit lower=\"1\" upper=\"-1\" effort=\"10\" velocity=\"2\"/>\n  </joint>\n"),
       {"j1", "lower is above upper"}},
      {"limit_negative_effort",
       robot(base + link("arm") +
             "  <joint name=\"j1\" type=\"revolute\">\n    <parent link=\"base\"/>\n"
             "    <child link=\"arm\"/>\n    <axis xyz=\"0 0 1\"/>\n"
             "    <limit lower=\"-1\" upper=\"1\" effort=\"-10\" velocity=\"2\"/>\n  </joint>\n"),
       {"j1", "negative", "-10"}},
      {"soft_limits_outside_the_range",
       robot(base + link("arm") +
             "  <joint name=\"j1\" type=\"revolute\">\n    <parent link=\"base\"/>\n"
             "    <child link=\"arm\"/>\n    <axis xyz=\"0 0 1\"/>\n"
             "    <limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/>\n"
             "    <safety_controller soft_lower_limit=\"-1.5\" soft_upper_limit=\"0.5\" k_velocity=\"1\"/>\n  </joint>\n"),
       {"j1", "safety_controller", "-1.5", "not an interval within"}},
      {"deep_nesting",
       robot(base + [] {
         std::string open, close;
         for (int k = 0; k < 40000; ++k) open += "<a>", close += "</a>";
         return open + close;
       }()),
       {"nested deeper than"}},
      // Nesting the depth scan used to miss, each of which overflowed tinyxml's stack: a '>'
      // after '/' inside a quoted value, end tags outside every element that drove the count
      // negative, a UTF-8 lead byte that makes tinyxml read the end tag's '<' as part of a
      // character, and an XML declaration whose quoted value tinyxml reads past its '?>'.
      {"deep_nesting_behind_quoted_slash", robot(base + repeat("<a x=\"/>\">", 40000) + repeat("</a>", 40000)),
       {"nested deeper than"}},
      {"deep_nesting_after_stray_end_tags",
       robot(base) + repeat("</a>", 40000) + repeat("<a>", 40000) + repeat("</a>", 40000),
       {"nested deeper than"}},
      {"end_tag_that_closes_another_element", robot("<a></b></a>"),
       {"line 3", "'</b>' does not close <a>"}},
      {"utf8_lead_byte_hides_end_tag",
       robot(repeat("<a>\xF0</a>", 40000)),  // robot() declares the text UTF-8
       {"line 3", "not UTF-8"}},
      {"declaration_read_past_its_end",
       "<?xml a=\" version=\">" + robot(base) + "\"?>" + robot(base + repeat("<a>", 40000)),
       {"line 1", "inside a value of the XML declaration"}},
      {"nul_byte", robot("") + std::string(1, '\0') + "<a>", {"line 4", "NUL byte"}},
      {"unquoted_attribute", robot("  <link name=base/>\n"), {"line 3", "without quotes", "<link>"}},
      // Entities tinyxml does not expand: "&m;" would stay in the value, and the subset's first
      // '>' would end the DOCTYPE (the file used to read as "no <robot> element").
      {"doctype_entities",
       "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [\n<!ENTITY m \"2.0\">\n]>\n" +
           robot(base).substr(std::string("<?xml version=\"1.0\"?>\n").size()),
       {"line 2", "DOCTYPE with an internal subset", "entities are not expanded"}},
  };
}

TEST(UrdfHostile, EveryBadFileIsAnErrorNamingWhatIsWrong) {
  for (const BadUrdf& c : badUrdfs()) {
    SCOPED_TRACE(c.name);
    const std::string msg = errorMessage([&] { load(c.xml); });
    for (const std::string& piece : c.pieces) EXPECT_MESSAGE_HAS(msg, piece);
  }
}

// A DOCTYPE without declarations is harmless: skipped, as tinyxml does.
TEST(UrdfHostile, ADoctypeWithoutAnInternalSubsetLoads) {
  const std::string xml = "<?xml version=\"1.0\"?>\n<!DOCTYPE robot SYSTEM \"robot.dtd\">\n" +
                          robot(link("base") + link("arm") + joint("j1", "revolute", "base", "arm"))
                              .substr(std::string("<?xml version=\"1.0\"?>\n").size());
  EXPECT_EQ(load(xml).nv, 1);
}

TEST(UrdfHostile, PointMassOnAFixedJointMergesIntoItsParent) {
  // A 2 kg payload with no rotational inertia, 0.3 m out on the arm.
  const std::string xml = robot(
      link("base") + link("arm") + joint("j1", "revolute", "base", "arm") +
      inertialLink("payload", "2", "ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"") +
      "  <joint name=\"mount\" type=\"fixed\">\n    <parent link=\"arm\"/>\n"
      "    <child link=\"payload\"/>\n    <origin xyz=\"0.3 0 0\"/>\n  </joint>\n");
  const Model m = load(xml);
  ASSERT_EQ(m.nv, 1);
  EXPECT_NEAR(m.inertias[1].m, 3.0, 1e-12);  // the arm's 1 kg and the payload's 2
  EXPECT_NEAR(m.inertias[1].com().x(), 0.2, 1e-12);  // (1 * 0 + 2 * 0.3) / 3
  // On a moving joint, on its axis, the same point mass leaves the joint without inertia.
  const std::string moving = robot(
      link("base") + inertialLink("arm", "2", "ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"") +
      joint("j1", "revolute", "base", "arm"));
  EXPECT_MESSAGE_HAS(errorMessage([&] { load(moving); }), "moves no inertia of its own along its axis");
}

TEST(UrdfHostile, BodiesOutOfDepthFirstOrderAreRefused) {
  Model m;
  const Inertia Y = Inertia::FromMassComInertia(1.0, Vec3::Zero(), Mat3::Identity() * 0.01);
  const int b1 = m.addBody(0, JointKind::Revolute, Vec3::UnitZ(), SE3::Identity(), Y, "j1", "l1");
  const int b2 = m.addBody(b1, JointKind::Revolute, Vec3::UnitZ(), SE3::Identity(), Y, "j2", "l2");
  m.addBody(b2, JointKind::Revolute, Vec3::UnitZ(), SE3::Identity(), Y, "j3", "l3");
  m.addBody(b1, JointKind::Revolute, Vec3::UnitZ(), SE3::Identity(), Y, "j4", "l4");  // fine
  m.addBody(0, JointKind::Revolute, Vec3::UnitZ(), SE3::Identity(), Y, "j5", "l5");   // fine
  EXPECT_MESSAGE_HAS(errorMessage([&] {
                       m.addBody(b2, JointKind::Revolute, Vec3::UnitZ(), SE3::Identity(), Y, "j6", "l6");
                     }),
                     "depth-first");
}

TEST(UrdfHostile, SingularMassMatrixIsRefused) {
  // Found by fuzz_urdf: every moving subtree has mass, yet M is singular. A free-flyer root
  // without an inertial that carries one revolute child has no inertia for the rotation of
  // the root about the joint axis (ABA then returned NaN) ...
  const std::string floating = robot(emptyLink("base") + link("arm") + joint("j1", "revolute", "base", "arm"));
  EXPECT_NO_THROW(load(floating));  // on a fixed base it is fine
  const std::string msg = errorMessage([&] { load(floating, {RootJoint::FreeFlyer, {}}); });
  EXPECT_MESSAGE_HAS(msg, "free-flyer root link 'base'");
  EXPECT_MESSAGE_HAS(msg, "singular");
  // ... and a link without an inertial between two joints of one axis makes their columns of
  // M equal. (A massless link between a revolute and a prismatic joint is fine:
  // MasslessBodyWithMassiveChildIsAccepted.)
  const std::string coaxial = robot(link("base") + emptyLink("mid") + link("tip") +
                                    joint("j1", "continuous", "base", "mid") +
                                    joint("j2", "continuous", "mid", "tip"));
  const std::string msg2 = errorMessage([&] { load(coaxial); });
  EXPECT_MESSAGE_HAS(msg2, "joint 'j1'");
  EXPECT_MESSAGE_HAS(msg2, "singular");
}

TEST(UrdfHostile, LongChainsLoadInLinearTime) {
  // 3000 links in a chain: the loop and subtree-mass checks used to be quadratic or worse.
  std::string body = link("l0");
  for (int k = 1; k < 3000; ++k) {
    body += link("l" + std::to_string(k)) +
            joint("j" + std::to_string(k), "revolute", "l" + std::to_string(k - 1), "l" + std::to_string(k));
  }
  const Model m = load(robot(body));
  EXPECT_EQ(m.nv, 2999);
}

}  // namespace
}  // namespace idmpc

// ------------------------------------------------------------------ idioms of real robot files

namespace idmpc {
namespace {
namespace idioms {

std::string inertial(double mass, const std::string& inertia, const std::string& origin = "0 0 0") {
  return "    <inertial>\n      <origin xyz=\"" + origin + "\"/>\n      <mass value=\"" + std::to_string(mass) +
         "\"/>\n      <inertia " + inertia + "/>\n    </inertial>\n";
}
std::string linkWith(const std::string& name, const std::string& inertial_text) {
  return "  <link name=\"" + name + "\">\n" + inertial_text + "  </link>\n";
}
const char* kBox = "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"";

bool anyWarningHas(const Model& model, const std::string& piece) {
  for (const std::string& w : model.load_warnings) {
    if (contains(w, piece)) return true;
  }
  return false;
}

UrdfOptions quiet(RootJoint root = RootJoint::Fixed) {
  UrdfOptions o;
  o.root = root;
  o.print_warnings = false;
  return o;
}
UrdfOptions strictOptions(RootJoint root = RootJoint::Fixed) {
  UrdfOptions o = quiet(root);
  o.strict = true;
  return o;
}

}  // namespace idioms

TEST(UrdfIdioms, DummyRootLinkMergesIntoTheTrunk) {
  using namespace idioms;
  // Go1's root: a 1e-6 kg link whose inertia is not a rigid body's, fixed to the real trunk.
  const std::string xml = robot(
      linkWith("base", "    <inertial>\n      <mass value=\"1e-6\"/>\n      <inertia ixx=\"1e-6\" ixy=\"1e-6\" "
                       "ixz=\"1e-6\" iyy=\"1e-6\" iyz=\"1e-6\" izz=\"1e-6\"/>\n    </inertial>\n") +
      linkWith("trunk", inertial(5.0, kBox)) + link("thigh") + joint("floating_base", "fixed", "base", "trunk") +
      joint("hip", "revolute", "trunk", "thigh"));
  const Model model = load(xml, quiet(RootJoint::FreeFlyer));
  EXPECT_EQ(model.nv, 7);
  EXPECT_NEAR(model.inertias[1].m, 5.0 + 1e-6, 1e-12);
  EXPECT_TRUE(anyWarningHas(model, "tiny mass")) << ::testing::PrintToString(model.load_warnings);
  EXPECT_TRUE(anyWarningHas(model, "triangle inequality"));
  EXPECT_EQ(model.frames[model.frameIndex("trunk")].kind, FrameKind::Body);
  EXPECT_EQ(model.frames[model.frameIndex("floating_base")].kind, FrameKind::Fixed);
  const std::string msg = errorMessage([&] { load(xml, strictOptions(RootJoint::FreeFlyer)); });
  EXPECT_MESSAGE_HAS(msg, "strict");
  EXPECT_MESSAGE_HAS(msg, "'base'");
}

TEST(UrdfIdioms, AJointAndALinkShareAName) {
  using namespace idioms;
  // ANYmal C: link LF_HAA (the drive, fixed to the base) is the parent of joint LF_HAA.
  std::string haa = joint("LF_HAA", "revolute", "LF_HAA", "LF_HIP");
  haa.replace(haa.find("<axis xyz=\"0 0 1\"/>"), 19, "<axis xyz=\"1 0 0\"/>");
  const std::string xml = robot(link("base") + link("LF_HAA") + link("LF_HIP") + link("LF_KFE") +
                                joint("base_LF_HAA", "fixed", "base", "LF_HAA") + haa +
                                // a joint and its own child link of one name coincide
                                joint("LF_KFE", "revolute", "LF_HIP", "LF_KFE"));
  const Model model = load(xml, quiet());
  EXPECT_EQ(model.nv, 2);
  const std::string msg = errorMessage([&] { model.frameIndex("LF_HAA"); });
  EXPECT_MESSAGE_HAS(msg, "ambiguous");
  EXPECT_MESSAGE_HAS(msg, "joint frame on body 'LF_HIP'");
  EXPECT_MESSAGE_HAS(msg, "body frame on body 'universe'");
  EXPECT_MESSAGE_HAS(msg, "LF_HAA@joint");
  const Frame& j = model.frames[model.frameIndex("LF_HAA@joint")];
  EXPECT_EQ(j.kind, FrameKind::Joint);
  EXPECT_EQ(model.body_names[j.body], "LF_HIP");
  EXPECT_EQ(model.frameIndex("LF_HAA", FrameKind::Body), model.frameIndex("LF_HAA@body"));
  EXPECT_EQ(model.frames[model.frameIndex("LF_HAA@body")].body, 0);
  EXPECT_EQ(model.frameIndex("LF_KFE"), model.frameIndex("LF_KFE@joint"));
  EXPECT_MESSAGE_HAS(errorMessage([&] { model.frameIndex("LF_HAA@operational"); }), "operational");
}

TEST(UrdfIdioms, MimicJointIsLockedWithAWarning) {
  using namespace idioms;
  auto slide = [](const std::string& name, const std::string& child, const std::string& extra) {
    std::string j = joint(name, "prismatic", "hand", child, extra);
    j.replace(j.find("lower=\"-1\""), 10, "lower=\"0\"");
    return j;
  };
  const std::string xml =
      robot(link("hand") + link("finger_left") + link("finger_right") +
            slide("finger_joint1", "finger_left", "") +
            slide("finger_joint2", "finger_right", "    <mimic joint=\"finger_joint1\" offset=\"0.25\"/>\n"));
  const Model locked = load(xml, quiet());
  EXPECT_EQ(locked.nv, 1);
  ASSERT_EQ(locked.load_warnings.size(), 1u);
  EXPECT_MESSAGE_HAS(locked.load_warnings[0], "'finger_joint2'");
  EXPECT_MESSAGE_HAS(locked.load_warnings[0], "locked at q = 0.25");
  const Frame& f = locked.frames[locked.frameIndex("finger_right")];
  EXPECT_EQ(f.kind, FrameKind::Body);
  EXPECT_NEAR(f.placement.p.z(), 0.1 + 0.25, 1e-12);  // origin 0.1, then 0.25 along z
  EXPECT_NEAR(locked.totalMass(), 1.0, 1e-12);  // the locked finger merges into the world
  UrdfOptions independent = quiet();
  independent.mimic = MimicJoints::Independent;
  const Model free = load(xml, independent);
  EXPECT_EQ(free.nv, 2);
  EXPECT_TRUE(free.load_warnings.empty());
  EXPECT_MESSAGE_HAS(errorMessage([&] { load(xml, strictOptions()); }), "finger_joint2");
}

TEST(UrdfIdioms, MasslessFootWithAnInertiaKeepsIt) {
  using namespace idioms;
  // Bolt's feet: mass 0 and a small inertia, on a fixed joint.
  const std::string xml = robot(link("base") + link("shank") + linkWith("foot", inertial(0.0, kBox)) +
                                joint("knee", "revolute", "base", "shank") +
                                joint("ankle", "fixed", "shank", "foot"));
  const Model model = load(xml, quiet());
  EXPECT_TRUE(anyWarningHas(model, "mass 0"));
  EXPECT_NEAR(model.inertias[1].m, 1.0, 1e-12);
  EXPECT_NEAR(model.inertias[1].inertiaAboutCom()(0, 0), 0.01 + 0.1, 1e-12);
}

TEST(UrdfIdioms, TriangleInequalityBrokenByRoundingWarns) {
  using namespace idioms;
  // Romeo: principal moments that miss I1 + I2 >= I3 in the last digits.
  const std::string xml = robot(link("base") + linkWith("arm", inertial(1.0, "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" "
                                                                          "iyy=\"0.1\" iyz=\"0\" izz=\"0.2000001\"")) +
                                joint("j", "revolute", "base", "arm"));
  const Model model = load(xml, quiet());
  EXPECT_TRUE(anyWarningHas(model, "triangle inequality"));
  EXPECT_MESSAGE_HAS(errorMessage([&] { load(xml, strictOptions()); }), "triangle inequality");
}

TEST(UrdfIdioms, AVisualUrdfdomCannotReadIsAWarning) {
  using namespace idioms;
  // urdfdom logs these and reads on; the dynamics do not use them.
  const std::string xml =
      robot("  <link name=\"base\">\n    <visual><geometry><mesh/></geometry></visual>\n  </link>\n" +
            std::string("  <link name=\"arm\">\n") + inertial(1.0, kBox) +
            "    <visual><geometry><box size=\"1 1 1\"/></geometry><material name=\"nowhere\"/></visual>\n"
            "  </link>\n" + joint("j", "revolute", "base", "arm"));
  const Model model = load(xml, quiet());
  EXPECT_EQ(model.nv, 1);
  EXPECT_TRUE(anyWarningHas(model, "filename")) << ::testing::PrintToString(model.load_warnings);
  EXPECT_TRUE(anyWarningHas(model, "'nowhere'"));
  EXPECT_MESSAGE_HAS(errorMessage([&] { load(xml, strictOptions()); }), "urdfdom");
}

TEST(UrdfIdioms, PointMassOnAMovingJoint) {
  using namespace idioms;
  // A pendulum bob: 2 kg, no rotational inertia, 0.5 m from a revolute axis (z).
  const std::string xml = robot(link("base") + linkWith("bob", inertial(2.0, "ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" "
                                                                          "iyz=\"0\" izz=\"0\"", "0.5 0 0")) +
                                joint("swing", "revolute", "base", "bob"));
  const Model model = load(xml, quiet());
  EXPECT_TRUE(model.load_warnings.empty()) << ::testing::PrintToString(model.load_warnings);
  EXPECT_NEAR(model.inertias[1].I(2, 2), 2.0 * 0.25, 1e-12);
}

TEST(UrdfIdioms, MergedInertiaThatIsNotPositiveSemiDefiniteIsAnError) {
  using namespace idioms;
  // A light link whose fixed child has a negative moment larger than the link's own.
  const std::string xml = robot(link("base") + linkWith("arm", inertial(1.0, kBox)) +
                                linkWith("bad", inertial(1.0, "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" "
                                                              "iyz=\"0\" izz=\"-0.5\"")) +
                                joint("j", "revolute", "base", "arm") + joint("arm_bad", "fixed", "arm", "bad"));
  const std::string msg = errorMessage([&] { load(xml, quiet()); });
  EXPECT_MESSAGE_HAS(msg, "positive semi-definite");
  EXPECT_MESSAGE_HAS(msg, "'arm'");
  EXPECT_MESSAGE_HAS(msg, "'bad'");
}

TEST(UrdfIdioms, DataThatWouldBeLostIsAnError) {
  using namespace idioms;
  const std::string two_inertials =
      robot(link("base") + linkWith("arm", inertial(1.0, kBox) + inertial(2.0, kBox)) + joint("j", "revolute", "base", "arm"));
  EXPECT_MESSAGE_HAS(errorMessage([&] { load(two_inertials); }), "second <inertial>");
  std::string two_masses = inertial(1.0, kBox);
  two_masses.insert(two_masses.find("      <inertia"), "      <mass value=\"3\"/>\n");
  EXPECT_MESSAGE_HAS(errorMessage([&] { load(robot(link("base") + linkWith("arm", two_masses) +
                                                   joint("j", "revolute", "base", "arm"))); }),
                     "second <mass>");
  EXPECT_MESSAGE_HAS(errorMessage([&] { load(robot(link("universe") + link("arm") +
                                                   joint("j", "revolute", "universe", "arm"))); }),
                     "'universe'");
  EXPECT_MESSAGE_HAS(errorMessage([&] {
                       load(robot(link("base") + link("arm") + joint("root_joint", "revolute", "base", "arm")),
                            quiet(RootJoint::FreeFlyer));
                     }),
                     "'root_joint'");
}

TEST(UrdfIdioms, NumbersThatBreakTheDynamicsAreErrors) {
  using namespace idioms;
  const std::string huge = robot(link("base") + linkWith("arm", inertial(1e308, kBox, "0.1 0 0")) +
                                 joint("j", "revolute", "base", "arm"));
  const std::string msg = errorMessage([&] { load(huge, quiet()); });
  EXPECT_MESSAGE_HAS(msg, "1e+308");
  EXPECT_MESSAGE_HAS(msg, "'arm'");
  std::string far = robot(link("base") + link("arm") + link("tip") + joint("j", "revolute", "base", "arm") +
                          joint("k", "revolute", "arm", "tip"));
  far.replace(far.rfind("0 0 0.1"), 7, "1e308 0 0");
  EXPECT_MESSAGE_HAS(errorMessage([&] { load(far, quiet()); }), "'k'");
  // A denormal point mass on a slide (ABA would divide by it): refused by the mass range.
  std::string denormal = robot(link("base") + linkWith("arm", inertial(0.0, "ixx=\"0\" ixy=\"0\" ixz=\"0\" "
                                                                        "iyy=\"0\" iyz=\"0\" izz=\"0\"")) +
                               joint("j", "prismatic", "base", "arm"));
  denormal.replace(denormal.find("0.000000"), 8, "1e-320");
  const std::string tiny_msg = errorMessage([&] { load(denormal, quiet()); });
  EXPECT_MESSAGE_HAS(tiny_msg, "'arm'");
  EXPECT_MESSAGE_HAS(tiny_msg, "outside");
}

TEST(UrdfIdioms, FilesThatAreNotURDFsNameWhatIsWrong) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  EXPECT_MESSAGE_HAS(errorMessage([&] { loadUrdf(dir); }), "is a directory");
  EXPECT_MESSAGE_HAS(errorMessage([] { loadUrdf("/dev/zero"); }), "larger than 64 MiB");
  EXPECT_MESSAGE_HAS(errorMessage([] { loadUrdf("/dev/null"); }), "is empty");
}

}  // namespace
}  // namespace idmpc
