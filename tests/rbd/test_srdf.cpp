// The SRDF reader (docs/conventions.md, "SRDF"): every shipped SRDF parses with its known
// states; groupStateConfiguration on ANYmal B; and every bad input throws idmpc::Error whose
// message names the element and the value.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include "idmpc/error.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/model.hpp"
#include "idmpc/rbd/srdf.hpp"

namespace idmpc {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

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

std::string srdfError(const std::string& xml) {
  return errorMessage([&] { readSrdfFromString(xml, "test.srdf"); });
}

// An SRDF around `body`.
std::string robot(const std::string& body) {
  return "<?xml version=\"1.0\" ?>\n<robot name=\"test\">\n" + body + "</robot>\n";
}

std::string modelFile(const std::string& relative) { return modelDirectory() + "/" + relative; }

// ------------------------------------------------------------------ the shipped SRDFs

struct ShippedSrdf {
  const char* file;
  const char* robot;
  std::vector<std::pair<const char*, size_t>> states;  // name, number of joints
  const char* group;                                    // the group of the first state
  size_t disabled_pairs;
};

class ShippedSrdfTest : public ::testing::TestWithParam<ShippedSrdf> {};

TEST_P(ShippedSrdfTest, ParsesWithItsStatesAndPairs) {
  const ShippedSrdf& expected = GetParam();
  const Srdf srdf = readSrdf(modelFile(expected.file));
  EXPECT_EQ(srdf.robot, expected.robot);
  EXPECT_EQ(srdf.source, modelFile(expected.file));
  ASSERT_EQ(srdf.group_states.size(), expected.states.size());
  for (size_t k = 0; k < expected.states.size(); ++k) {
    const SrdfGroupState& s = srdf.group_states[k];
    EXPECT_EQ(s.name, expected.states[k].first);
    EXPECT_EQ(s.joint_values.size(), expected.states[k].second) << s.name;
    for (const auto& [joint, values] : s.joint_values) {
      // One value per joint, seven (x y z qx qy qz qw, identity rotation) for the root.
      if (joint == "root_joint") {
        ASSERT_EQ(values.size(), 7u) << s.name;
        EXPECT_EQ(values[3], 0.0);
        EXPECT_EQ(values[6], 1.0);
      } else {
        EXPECT_EQ(values.size(), 1u) << s.name << " " << joint;
      }
    }
  }
  EXPECT_EQ(srdf.group_states.front().group, expected.group);
  EXPECT_EQ(srdf.disabled_collisions.size(), expected.disabled_pairs);
  for (const SrdfDisabledCollision& pair : srdf.disabled_collisions) {
    EXPECT_FALSE(pair.link1.empty());
    EXPECT_FALSE(pair.link2.empty());
    EXPECT_THAT(std::string("Adjacent Never Default"), HasSubstr(pair.reason));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Models, ShippedSrdfTest,
    ::testing::Values(
        ShippedSrdf{"anymal_c/anymal.srdf", "anymal", {{"standing", 13}}, "whole_body", 270},
        ShippedSrdf{"go1/go1.srdf", "go1", {{"standing", 13}}, "whole_body", 658},
        ShippedSrdf{"panda/panda.srdf", "panda", {{"default", 8}}, "arm_and_hand", 35},
        ShippedSrdf{"solo12/solo.srdf",
                    "solo",
                    {{"standing", 13}, {"straight_standing", 13}},
                    "all_legs",
                    12},
        ShippedSrdf{"talos/talos.srdf", "talos", {{"half_sitting", 31}}, "all", 459}));

TEST(ShippedSrdf, AnymalStandingValuesAndFirstPair) {
  const Srdf srdf = readSrdf(modelFile("anymal_c/anymal.srdf"));
  const SrdfGroupState& standing = srdf.groupState("standing");
  EXPECT_EQ(standing.joint_values.at("root_joint"),
            (std::vector<double>{0.0, 0.0, 0.528, 0.0, 0.0, 0.0, 1.0}));
  EXPECT_EQ(standing.joint_values.at("LF_HAA"), std::vector<double>{-0.1});
  EXPECT_EQ(standing.joint_values.at("RH_KFE"), std::vector<double>{1.0});
  const SrdfDisabledCollision& first = srdf.disabled_collisions.front();
  EXPECT_EQ(first.link1, "LF_FOOT");
  EXPECT_EQ(first.link2, "LF_HFE");
  EXPECT_EQ(first.reason, "Never");
}

// ------------------------------------------------------------------ configurations

// ANYmal B on a free-flyer named root_joint, its legs limited to +-9.42 rad.
class AnymalStateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new Model(loadModel(modelFile("anymal/anymal.urdf@floating")));
  }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }
  static int iq(const std::string& joint) {
    return model_->joints[model_->jointIndex(joint)].idx_q;
  }
  static Model* model_;
};
Model* AnymalStateTest::model_ = nullptr;

const char* const kCrouch =
    "  <group_state name=\"crouch\" group=\"legs\">\n"
    "    <joint name=\"root_joint\" value=\"0.1 -0.2 0.45  0 0 0.6 0.8\"/>\n"
    "    <joint name=\"LF_HFE\" value=\"0.9\"/>\n"
    "    <joint name=\"RH_KFE\" value=\"+1.25\"/>\n"
    "    <joint name=\"LF_ADAPTER_TO_FOOT\" value=\"0\"/>\n"
    "    <joint name=\"gripper\" value=\"0.01\"/>\n"
    "  </group_state>\n"
    "  <group_state name=\"zero\" group=\"legs\"/>\n";

TEST_F(AnymalStateTest, WritesTheStateIntoTheNeutralConfiguration) {
  const Srdf srdf = readSrdfFromString(robot(kCrouch));
  std::vector<std::string> skipped;
  const VectorX q = groupStateConfiguration(*model_, srdf, "crouch", &skipped);
  ASSERT_EQ(q.size(), model_->nq);
  VectorX expected = neutralConfiguration(*model_);
  expected.head<7>() << 0.1, -0.2, 0.45, 0.0, 0.0, 0.6, 0.8;
  expected[iq("LF_HFE")] = 0.9;
  expected[iq("RH_KFE")] = 1.25;
  EXPECT_LT((q - expected).cwiseAbs().maxCoeff(), 1e-15) << q.transpose();
  // The joints the model does not have, in name order.
  EXPECT_EQ(skipped, (std::vector<std::string>{"LF_ADAPTER_TO_FOOT", "gripper"}));
  // A state without joints is the neutral configuration.
  EXPECT_EQ(groupStateConfiguration(*model_, srdf, "zero"), neutralConfiguration(*model_));
}

TEST_F(AnymalStateTest, AnymalCStandingFitsAnymalB) {
  // ANYmal C's SRDF names the same twelve leg joints as ANYmal B's URDF.
  const Srdf srdf = readSrdf(modelFile("anymal_c/anymal.srdf"));
  std::vector<std::string> skipped;
  const VectorX q = groupStateConfiguration(*model_, srdf, "standing", &skipped);
  EXPECT_TRUE(skipped.empty());
  EXPECT_EQ(q[2], 0.528);
  EXPECT_EQ(q[6], 1.0);
  EXPECT_EQ(q[iq("LF_HAA")], -0.1);
  EXPECT_EQ(q[iq("LH_HFE")], -0.7);
  EXPECT_EQ(q[iq("RF_KFE")], -1.0);
}

TEST_F(AnymalStateTest, NormalisesANearUnitQuaternion) {
  const Srdf srdf = readSrdfFromString(robot(
      "<group_state name=\"s\" group=\"g\"><joint name=\"root_joint\" "
      "value=\"0 0 0.5 0 0 0.7071 0.7071\"/></group_state>"));
  const VectorX q = groupStateConfiguration(*model_, srdf, "s");
  EXPECT_NEAR(q.segment<4>(3).norm(), 1.0, 1e-15);
  EXPECT_NEAR(q[5], std::sqrt(0.5), 1e-15);
}

TEST(SrdfConfiguration, FixedBaseModelSkipsTheRoot) {
  const Model model = loadModel(modelFile("anymal/anymal.urdf"));
  ASSERT_FALSE(model.hasFreeFlyerRoot());
  const Srdf srdf = readSrdf(modelFile("anymal_c/anymal.srdf"));
  std::vector<std::string> skipped;
  const VectorX q = groupStateConfiguration(model, srdf, "standing", &skipped);
  EXPECT_EQ(skipped, std::vector<std::string>{"root_joint"});
  EXPECT_EQ(q[model.joints[model.jointIndex("LF_HFE")].idx_q], 0.7);
}

// A free-flyer with another name than root_joint, and a revolute joint on it.
Model freeFlyerNamedBase() {
  Model model;
  const Inertia box = Inertia::FromMassComInertia(1.0, Vec3::Zero(), 0.01 * Mat3::Identity());
  model.addBody(0, JointKind::FreeFlyer, Vec3::UnitZ(), SE3::Identity(), box, "base_ff", "base");
  model.addBody(1, JointKind::Revolute, Vec3::UnitY(), SE3::Identity(), box, "hinge", "arm");
  model.setLimits("hinge", -1.0, 1.0, 10.0, 10.0);
  return model;
}

TEST(SrdfConfiguration, RootJointNamesTheFreeFlyerWhateverItsName) {
  const Model model = freeFlyerNamedBase();
  const Srdf srdf = readSrdfFromString(robot(
      "<group_state name=\"s\" group=\"g\"><joint name=\"root_joint\" value=\"1 2 3 0 0 0 1\"/>"
      "<joint name=\"hinge\" value=\"-1\"/></group_state>"
      "<group_state name=\"both\" group=\"g\"><joint name=\"root_joint\" value=\"1 2 3 0 0 0 1\"/>"
      "<joint name=\"base_ff\" value=\"0 0 0 0 0 0 1\"/></group_state>"));
  VectorX expected(8);
  expected << 1, 2, 3, 0, 0, 0, 1, -1;
  EXPECT_EQ(groupStateConfiguration(model, srdf, "s"), expected);
  EXPECT_THAT(errorMessage([&] { groupStateConfiguration(model, srdf, "both"); }),
              AllOf(HasSubstr("group_state 'both'"), HasSubstr("'root_joint'"),
                    HasSubstr("'base_ff'"), HasSubstr("both name")));
}

TEST_F(AnymalStateTest, BadStatesNameTheJointAndValue) {
  auto message = [&](const std::string& joints) {
    const Srdf srdf = readSrdfFromString(
        robot("<group_state name=\"bad\" group=\"g\">" + joints + "</group_state>"));
    return errorMessage([&] { groupStateConfiguration(*model_, srdf, "bad"); });
  };
  // Outside the position range: joint, value and range.
  EXPECT_THAT(message("<joint name=\"LF_KFE\" value=\"10\"/>"),
              AllOf(HasSubstr("group_state 'bad'"), HasSubstr("joint 'LF_KFE'"), HasSubstr("10"),
                    HasSubstr("[-9.42, 9.42]")));
  // The wrong number of values for the joint.
  EXPECT_THAT(message("<joint name=\"LF_KFE\" value=\"0.1 0.2\"/>"),
              AllOf(HasSubstr("joint 'LF_KFE'"), HasSubstr("2 values"), HasSubstr("takes 1")));
  EXPECT_THAT(message("<joint name=\"root_joint\" value=\"0 0 0.5 0 0 1\"/>"),
              AllOf(HasSubstr("joint 'root_joint'"), HasSubstr("6 values"),
                    HasSubstr("free-flyer"), HasSubstr("takes 7")));
  // A quaternion that is not of unit norm.
  EXPECT_THAT(message("<joint name=\"root_joint\" value=\"0 0 0.5 0 0 0 2\"/>"),
              AllOf(HasSubstr("joint 'root_joint'"), HasSubstr("quaternion"), HasSubstr("norm 2")));
  EXPECT_THAT(message("<joint name=\"root_joint\" value=\"0 0 0.5 0 0 0 0\"/>"),
              AllOf(HasSubstr("joint 'root_joint'"), HasSubstr("norm 0")));
}

TEST_F(AnymalStateTest, UnknownStateListsTheStates) {
  const Srdf srdf = readSrdfFromString(robot(kCrouch), "crouch.srdf");
  EXPECT_THAT(errorMessage([&] { groupStateConfiguration(*model_, srdf, "standing"); }),
              AllOf(HasSubstr("'crouch.srdf'"), HasSubstr("no group_state 'standing'"),
                    HasSubstr("crouch zero")));
  const Srdf empty = readSrdfFromString(robot(""));
  EXPECT_THAT(errorMessage([&] { groupStateConfiguration(*model_, empty, "standing"); }),
              HasSubstr("the file has none"));
}

// ------------------------------------------------------------------ bad files and text

TEST(SrdfErrors, MissingUnreadableAndOversizedFiles) {
  EXPECT_THAT(errorMessage([] { readSrdf("/nonexistent/robot.srdf"); }),
              AllOf(HasSubstr("'/nonexistent/robot.srdf'"), HasSubstr("cannot be opened")));
  EXPECT_THAT(errorMessage([] { readSrdf(modelDirectory()); }), HasSubstr("cannot be read"));
  // A sparse file one byte over the limit, and a text of that size.
  const std::filesystem::path big =
      std::filesystem::temp_directory_path() / ("idmpc_test_srdf_" + std::to_string(::getpid()));
  { std::ofstream(big.string()) << "<robot/>"; }
  std::filesystem::resize_file(big, kMaxSrdfBytes + 1);
  EXPECT_THAT(errorMessage([&] { readSrdf(big.string()); }),
              AllOf(HasSubstr(big.string()), HasSubstr("larger than 67108864 bytes")));
  std::filesystem::resize_file(big, 0);
  EXPECT_THAT(errorMessage([&] { readSrdf(big.string()); }),
              AllOf(HasSubstr(big.string()), HasSubstr("is empty")));
  std::filesystem::remove(big);
  EXPECT_THAT(srdfError(std::string(kMaxSrdfBytes + 1, ' ')),
              AllOf(HasSubstr("'test.srdf'"), HasSubstr("67108865 bytes")));
}

TEST(SrdfErrors, MalformedXmlAndNoRobot) {
  EXPECT_THAT(srdfError(""), AllOf(HasSubstr("'test.srdf': malformed XML: "),
                                   HasSubstr("empty")));
  EXPECT_THAT(srdfError("<robot name=\"x\"><group_state></robot>"),
              AllOf(HasSubstr("malformed XML at line 1"), HasSubstr("'</robot>'"),
                    HasSubstr("does not close <group_state>")));
  EXPECT_THAT(srdfError("<robot name=\"x\">\n<group_state name=\"s\" group=\"g\">"),
              HasSubstr("malformed XML"));
  EXPECT_THAT(srdfError("<robot name=x/>"), HasSubstr("attribute value without quotes in <robot>"));
  EXPECT_THAT(srdfError("<?xml version=\"1.0\"?>\n<model name=\"x\"/>"),
              AllOf(HasSubstr("'test.srdf'"), HasSubstr("no <robot> element")));
}

TEST(SrdfErrors, DeepNestingIsRefusedBeforeParsing) {
  auto nested = [](int depth) {
    std::string xml = "<robot name=\"x\">";
    for (int k = 1; k < depth; ++k) xml += "<a>";
    for (int k = 1; k < depth; ++k) xml += "</a>";
    return xml + "</robot>";
  };
  EXPECT_NO_THROW(readSrdfFromString(nested(200)));
  EXPECT_THAT(srdfError(nested(201)), HasSubstr("nested deeper than 200 levels"));
  // Far deeper than tinyxml's recursion could take.
  EXPECT_THAT(srdfError(nested(1000000)), HasSubstr("nested deeper than 200 levels"));
}

TEST(SrdfErrors, MarkupThatWouldHideAnEndTagFromTheScanIsRefused) {
  // A UTF-8 lead byte would make tinyxml read the '<' after it as part of one character.
  EXPECT_THAT(srdfError("<robot><a>\xC3</a></robot>"), HasSubstr("not UTF-8"));
  // A declaration whose value holds '>' (tinyxml reads past it).
  EXPECT_THAT(srdfError("<?xml version=\"1>\"?><robot/>"), HasSubstr("XML declaration"));
  EXPECT_THAT(srdfError("<?xml a=\" version=\" ?><robot/>"), HasSubstr("XML declaration"));
  EXPECT_THAT(srdfError("<robot/>\xEF\xBB\xBF"), HasSubstr("U+FEFF"));
  EXPECT_THAT(srdfError(std::string("<robot>\0</robot>", 16)), HasSubstr("NUL byte"));
  // What the scan skips as tinyxml does: comments, CDATA, a DOCTYPE, a byte-order mark.
  const Srdf srdf = readSrdfFromString(
      "\xEF\xBB\xBF<?xml version='1.0' encoding='UTF-8'?><!DOCTYPE robot>\n"
      "<!-- <a><a> --><robot name=\"r\"><![CDATA[<a><a>]]>\n"
      "<group_state name=\"s\" group=\"g\"><joint name=\"j\" value=\"1\"/></group_state>"
      "</robot >");
  EXPECT_EQ(srdf.robot, "r");
  EXPECT_EQ(srdf.group_states.at(0).joint_values.at("j"), std::vector<double>{1.0});
}

TEST(SrdfErrors, GroupStatesNameTheElement) {
  EXPECT_THAT(srdfError(robot("<group_state group=\"g\"/>")),
              AllOf(HasSubstr("'test.srdf'"), HasSubstr("<group_state> at line 3 has no name")));
  EXPECT_THAT(srdfError(robot("<group_state name=\"s\"/>")),
              AllOf(HasSubstr("group_state 's'"), HasSubstr("has no group")));
  EXPECT_THAT(srdfError(robot("<group_state name=\"s\" group=\"g\"/>\n"
                              "<group_state name=\"s\" group=\"g\"/>")),
              AllOf(HasSubstr("group_state 's'"), HasSubstr("defined twice (line 4)")));
}

TEST(SrdfErrors, JointsNameTheStateJointAndValue) {
  auto jointError = [](const std::string& joints) {
    return srdfError(robot("<group_state name=\"s\" group=\"g\">\n" + joints + "</group_state>"));
  };
  EXPECT_THAT(jointError("<joint value=\"1\"/>"),
              AllOf(HasSubstr("group_state 's'"), HasSubstr("<joint> at line 4 has no name")));
  EXPECT_THAT(jointError("<joint name=\"LF_HAA\"/>"),
              AllOf(HasSubstr("group_state 's'"), HasSubstr("<joint name=\"LF_HAA\">"),
                    HasSubstr("has no value")));
  EXPECT_THAT(jointError("<joint name=\"LF_HAA\" value=\"\"/>"), HasSubstr("has no value"));
  EXPECT_THAT(jointError("<joint name=\"LF_HAA\" value=\" \"/>"), HasSubstr("the value is empty"));
  for (const char* bad : {"abc", "1.5x", "nan", "inf", "-inf", "0x10", "1e999", "1,5", "--1",
                          "+-1", "+"}) {
    EXPECT_THAT(jointError(std::string("<joint name=\"LF_HAA\" value=\"") + bad + "\"/>"),
                AllOf(HasSubstr("group_state 's'"), HasSubstr("<joint name=\"LF_HAA\""),
                      HasSubstr("at line 4"),
                      HasSubstr(std::string("'") + bad + "' is not a finite number")));
  }
  EXPECT_THAT(jointError("<joint name=\"root_joint\" value=\"0 0 x 0 0 0 1\"/>"),
              AllOf(HasSubstr("value=\"0 0 x 0 0 0 1\""), HasSubstr("'x' is not a finite number")));
  EXPECT_THAT(jointError("<joint name=\"a\" value=\"1\"/>\n<joint name=\"a\" value=\"2\"/>"),
              AllOf(HasSubstr("joint 'a'"), HasSubstr("listed twice (line 5)")));
  // What a value may look like.
  const Srdf srdf = readSrdfFromString(robot(
      "<group_state name=\"s\" group=\"g\"><joint name=\"a\" value=\" +1.5\t-2e-3\n0. .5 \"/>"
      "</group_state>"));
  EXPECT_EQ(srdf.group_states[0].joint_values.at("a"), (std::vector<double>{1.5, -2e-3, 0.0, 0.5}));
}

TEST(SrdfErrors, DisabledCollisionsNameTheElement) {
  EXPECT_THAT(srdfError(robot("<disable_collisions link1=\"a\" reason=\"Never\"/>")),
              AllOf(HasSubstr("<disable_collisions> at line 3"), HasSubstr("has no link2")));
  EXPECT_THAT(srdfError(robot("<disable_collisions link2=\"a\"/>")), HasSubstr("has no link1"));
  const Srdf srdf = readSrdfFromString(robot("<disable_collisions link1=\"a\" link2=\"b\"/>"));
  ASSERT_EQ(srdf.disabled_collisions.size(), 1u);
  EXPECT_EQ(srdf.disabled_collisions[0].reason, "");
}

}  // namespace
}  // namespace idmpc
