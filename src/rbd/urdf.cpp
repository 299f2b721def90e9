#include "idmpc/rbd/urdf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "idmpc/error.hpp"
#include "joint_kernels.hpp"
#include "urdf_checks.hpp"
#include "urdf_structure.hpp"
#include "xml_scan.hpp"

namespace idmpc {
namespace {

using detail::Warnings;
using detail::XmlJoint;

// Collects what urdfdom reports through console_bridge, so that its reasons reach our message.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  CapturedLog() { console_bridge::useOutputHandler(this); }
  ~CapturedLog() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) text_ += (text_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

SE3 toSE3(const urdf::Pose& pose) {
  const Quat q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return SE3(q.normalized().toRotationMatrix(),
             Vec3(pose.position.x, pose.position.y, pose.position.z));
}

// Mass below which a link is reported as tiny (a dummy link: docs/conventions.md, "Models and
// URDF").
constexpr double kTinyMass = 1e-4;
// The range of masses (kg) and lengths (m) a file may give; docs/conventions.md, "Models and URDF".
constexpr double kMinMass = 1e-15, kMaxMass = 1e12, kMaxLength = 1e6;

// The link's inertia in its own frame. A negative or non-finite mass is an error; what is odd
// but usable is a warning: a mass under kTinyMass, a massless link with a rotational inertia
// (kept as it is), principal moments that violate the triangle inequality or are negative
// (the merged body is checked after merging, in checkMergedInertias of urdf_checks.cpp).
Inertia linkInertia(const urdf::Link& link, const std::string& source, Warnings& warnings) {
  if (!link.inertial) return Inertia::Zero();
  const urdf::Inertial& in = *link.inertial;
  if (!std::isfinite(in.mass) || in.mass < 0.0) {
    fail("URDF '", source, "': link '", link.name, "' has a negative or non-finite mass (",
         in.mass, ")");
  }
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) fail("URDF '", source, "': link '", link.name, "' has a non-finite inertia");
  const SE3 lMc = toSE3(in.origin);
  if (!lMc.p.allFinite() || !lMc.R.allFinite()) {
    fail("URDF '", source, "': link '", link.name, "' has a non-finite inertial origin");
  }
  // Beyond these, products in the dynamics overflow or lose every digit (a mass of 1e308, a
  // denormal 1e-320 that ABA divides by).
  if (in.mass != 0.0 && !(in.mass >= kMinMass && in.mass <= kMaxMass)) {
    fail("URDF '", source, "': link '", link.name, "' has mass ", in.mass, " kg, outside [", kMinMass,
         ", ", kMaxMass, "] (or 0), the range the dynamics compute with");
  }
  if (I.cwiseAbs().maxCoeff() > kMaxMass || lMc.p.norm() > kMaxLength) {
    fail("URDF '", source, "': link '", link.name, "' has an inertia entry above ", kMaxMass,
         " kg m^2 or a centre of mass farther than ", kMaxLength, " m");
  }
  if (in.mass == 0.0 && I.isZero(0.0)) return Inertia::Zero();
  if (in.mass > 0.0 && in.mass < kTinyMass) {
    warnings.add("link '", link.name, "' has a tiny mass (", in.mass, " kg), as a dummy link has");
  }
  if (in.mass == 0.0) {
    warnings.add("link '", link.name, "' has mass 0 but a rotational inertia; it is kept as given");
  }
  if (!I.isZero(0.0)) {
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
    const Vec3 l = eig.eigenvalues();  // ascending
    if (l[0] < -1e-12 * l.cwiseAbs().maxCoeff()) {
      warnings.add("link '", link.name, "' has an inertia that is not positive semi-definite "
                   "(principal moments ", l.transpose(), "); the body it merges into is checked");
    } else if (l[0] + l[1] < l[2] * (1.0 - 1e-9)) {
      // A rigid body's principal moments satisfy the triangle inequality I1 + I2 >= I3.
      warnings.add("link '", link.name, "' has principal moments of inertia ", l.transpose(),
                   " that violate the triangle inequality (", l[0], " + ", l[1], " < ", l[2],
                   "); no rigid body has them");
    }
  }
  // With m = 0, I about the link origin is the given I (the centre of mass plays no role).
  return Inertia::FromMassComInertia(in.mass, lMc.p, lMc.R * I * lMc.R.transpose());
}

// urdfdom's model of the file, and what it logged. It refuses every malformed joint, link
// name or tree; it reads on after a visual, collision or material it cannot parse (the
// inertials were checked before it, in checkInertialText), which loses nothing the dynamics
// use: the caller reports that log as a warning.
urdf::ModelInterfaceSharedPtr parseWithUrdfdom(const std::string& xml, const std::string& source,
                                               std::string& log_text) {
  CapturedLog log;
  urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(xml);
  if (!urdf_model) {
    fail("URDF '", source, "': urdfdom rejected the file: ",
         log.text().empty() ? std::string("no reason given") : log.text());
  }
  log_text = log.text();
  return urdf_model;
}

// The body and placement (bMl) of every link placed so far.
using LinkBodies = std::map<std::string, std::pair<int, SE3>>;

// The state of one load: the model built so far, the file, and where each link went.
struct Loader {
  Model& model;
  const urdf::ModelInterface& urdf_model;
  const UrdfOptions& options;
  const std::string& source;
  Warnings& warnings;
  LinkBodies link_body;
  std::vector<std::vector<std::string>> body_links;  // the links merged into each body
};

// The root link: a free-flyer body or a frame on the world.
void addRootLink(Loader& L, const std::string& root) {
  const urdf::LinkConstSharedPtr link = L.urdf_model.getLink(root);
  const Inertia Y = linkInertia(*link, L.source, L.warnings);
  if (L.options.root == RootJoint::FreeFlyer) {
    const int b = L.model.addBody(0, JointKind::FreeFlyer, Vec3::Zero(), SE3::Identity(), Y,
                                  "root_joint", root);
    L.link_body[root] = {b, SE3::Identity()};
    L.body_links.push_back({root});
  } else {
    L.model.addFrame(Frame{root, 0, SE3::Identity(), FrameKind::Body});
    L.link_body[root] = {0, SE3::Identity()};
  }
}

// The <limit> of a moving joint, checked.
void setJointLimits(Model& model, const XmlJoint& xj, const urdf::JointLimits& lim,
                    const std::string& source) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!std::isfinite(lim.lower) || !std::isfinite(lim.upper) || !std::isfinite(lim.velocity) ||
      !std::isfinite(lim.effort)) {
    fail("URDF '", source, "': joint '", xj.name, "' has a non-finite <limit>");
  }
  if (lim.lower > lim.upper) {
    fail("URDF '", source, "': joint '", xj.name, "' has <limit lower=", lim.lower,
         " upper=", lim.upper, ">: lower is above upper");
  }
  if (lim.effort < 0.0 || lim.velocity < 0.0) {
    fail("URDF '", source, "': joint '", xj.name, "' has a negative <limit> (effort ",
         lim.effort, ", velocity ", lim.velocity, ")");
  }
  // Continuous joints have no position limits; lower = upper (urdfdom's 0 when not
  // given) means none; effort or velocity 0 means not given.
  const bool has_range = xj.type != "continuous" && lim.lower < lim.upper;
  model.setLimits(xj.name, has_range ? lim.lower : -inf, has_range ? lim.upper : inf,
                  lim.velocity > 0.0 ? lim.velocity : inf, lim.effort > 0.0 ? lim.effort : inf);
}

// The <safety_controller> soft position range of a joint with a position range (a continuous
// joint has none to soften), checked to lie within it.
void setSoftLimits(Model& model, const XmlJoint& xj, const urdf::JointSafety& safety, const std::string& source) {
  const int iq = model.joints[model.jointIndex(xj.name)].idx_q;
  if (std::isinf(model.lower_position_limit[iq])) return;
  if (!std::isfinite(safety.soft_lower_limit) || !std::isfinite(safety.soft_upper_limit)) {
    fail("URDF '", source, "': joint '", xj.name, "' has a non-finite <safety_controller> limit");
  }
  const double lo = model.lower_position_limit[iq], hi = model.upper_position_limit[iq];
  if (!(safety.soft_lower_limit <= safety.soft_upper_limit && safety.soft_lower_limit >= lo &&
        safety.soft_upper_limit <= hi)) {
    fail("URDF '", source, "': joint '", xj.name, "' has <safety_controller soft_lower_limit=",
         safety.soft_lower_limit, " soft_upper_limit=", safety.soft_upper_limit,
         ">: not an interval within its <limit> [", lo, ", ", hi, "]");
  }
  model.setSoftLimits(xj.name, safety.soft_lower_limit, safety.soft_upper_limit);
}

// A mimic joint's reference position: offset + multiplier * 0, moved into its range.
double mimicReference(const XmlJoint& xj, const urdf::Joint& joint) {
  double q = xj.mimic_offset;
  if (joint.limits && xj.type != "continuous" && joint.limits->lower < joint.limits->upper) {
    q = std::clamp(q, joint.limits->lower, joint.limits->upper);
  }
  return q;
}

// One joint and its child link: a fixed (or locked mimic) joint merges the child into the
// parent body (docs/conventions.md, "Models and URDF"), a moving one adds a body.
void addJoint(Loader& L, const XmlJoint& xj) {
  Model& model = L.model;
  const urdf::JointConstSharedPtr joint = L.urdf_model.getJoint(xj.name);
  const urdf::LinkConstSharedPtr child = L.urdf_model.getLink(xj.child);
  const auto [parent_body, bMp] = L.link_body.at(xj.parent);
  SE3 bMj = bMp * toSE3(joint->parent_to_joint_origin_transform);
  if (!(toSE3(joint->parent_to_joint_origin_transform).p.norm() <= kMaxLength)) {
    fail("URDF '", L.source, "': joint '", xj.name, "' has an <origin> farther than ", kMaxLength,
         " m from its parent link");
  }
  const Inertia Y = linkInertia(*child, L.source, L.warnings);
  const Vec3 axis(joint->axis.x, joint->axis.y, joint->axis.z);
  const bool moving = xj.type != "fixed";
  const JointKind kind = xj.type == "prismatic" ? JointKind::Prismatic : JointKind::Revolute;
  if (moving && !(axis.norm() > 1e-9)) {
    fail("URDF '", L.source, "': joint '", xj.name, "' has a zero axis");
  }
  // A <mimic> on a fixed joint has nothing to couple; on a moving joint it is locked unless
  // the options keep it.
  const bool locked = moving && xj.mimic && L.options.mimic == MimicJoints::Lock;
  if (locked) {
    const double q = mimicReference(xj, *joint);
    L.warnings.add("joint '", xj.name, "' mimics another joint: it is locked at q = ", q,
                   " (UrdfOptions::mimic = Independent keeps it as a joint)");
    bMj = bMj * kernels::jointTransform(kind, axis.normalized(), q);
  }
  if (!moving || locked) {
    if (parent_body == 0 && L.options.root == RootJoint::Fixed) {
      // Mass fixed to the world plays no role in the dynamics.
    } else {
      model.appendInertia(parent_body, Y.transformedBy(bMj));
      L.body_links[parent_body - 1].push_back(xj.child);
    }
    model.addFrame(Frame{xj.name, parent_body, bMj, FrameKind::Fixed});
    model.addFrame(Frame{xj.child, parent_body, bMj, FrameKind::Body});
    L.link_body[xj.child] = {parent_body, bMj};
    return;
  }
  const int b = model.addBody(parent_body, kind, axis, bMj, Y, xj.name, xj.child);
  L.body_links.push_back({xj.child});
  if (joint->limits) setJointLimits(model, xj, *joint->limits, L.source);
  if (joint->safety && joint->limits) setSoftLimits(model, xj, *joint->safety, L.source);
  L.link_body[xj.child] = {b, SE3::Identity()};
}

}  // namespace

Model loadUrdfFromString(const std::string& xml, const UrdfOptions& options,
                         const std::string& source) {
  if (xml.size() > kMaxUrdfBytes) {
    fail("URDF '", source, "' has ", xml.size(), " bytes, more than the ", kMaxUrdfBytes,
         " the loader reads");
  }
  const detail::XmlStructure s = detail::readStructure(xml, options, source);
  const std::string root = detail::findRoot(s, source);
  std::string urdfdom_log;
  const urdf::ModelInterfaceSharedPtr urdf_model = parseWithUrdfdom(xml, source, urdfdom_log);

  Model model;
  Warnings warnings(model, options, source);
  if (!urdfdom_log.empty()) {
    warnings.add("urdfdom: ", urdfdom_log, " (visuals, collisions and materials play no role in the dynamics)");
  }
  Loader loader{model, *urdf_model, options, source, warnings, {}, {}};
  addRootLink(loader, root);
  // Depth-first over the document order of the joints.
  std::map<std::string, std::vector<const XmlJoint*>> children;
  for (const XmlJoint& j : s.joints) children[j.parent].push_back(&j);
  std::vector<const XmlJoint*> stack;
  auto pushChildren = [&](const std::string& link) {
    auto it = children.find(link);
    if (it == children.end()) return;
    for (auto r = it->second.rbegin(); r != it->second.rend(); ++r) stack.push_back(*r);
  };
  pushChildren(root);
  while (!stack.empty()) {
    const XmlJoint& xj = *stack.back();
    stack.pop_back();
    addJoint(loader, xj);
    pushChildren(xj.child);
  }

  detail::checkLoadedModel(model, loader.body_links, source);
  for (const std::string& name : options.passive_joints) {
    if (!model.hasJoint(name)) {
      fail("URDF '", source, "': passive joint '", name, "' is not a moving joint of the model");
    }
    model.setPassive(name);
  }
  return model;
}

Model loadUrdf(const std::string& path, const UrdfOptions& options) {
  return loadUrdfFromString(detail::readXmlFile(path, "URDF", kMaxUrdfBytes), options, path);
}

}  // namespace idmpc