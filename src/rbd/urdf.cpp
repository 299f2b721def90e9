#include "idmpc/rbd/urdf.hpp"

#include "xml_scan.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/rnea.hpp"

namespace idmpc {
namespace {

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

struct XmlJoint {
  std::string name, type, parent, child;
  int line = 0;
  bool mimic = false;  // has a <mimic> element
  double mimic_offset = 0.0;
};

// The structure of the document, read with tinyxml before urdfdom sees it, so that every
// structural error can name its element and line.
struct XmlStructure {
  std::vector<std::string> links;
  std::vector<XmlJoint> joints;  // document order
};

// A number attribute, read strictly: the whole text must be one finite number.
double strictNumber(const char* text, const std::string& where, const std::string& source) {
  if (text == nullptr) fail("URDF '", source, "': ", where, " is missing");
  char* end = nullptr;
  const double x = std::strtod(text, &end);
  while (end && (*end == ' ' || *end == '\t' || *end == '\n')) ++end;
  if (end == text || (end && *end != '\0') || !std::isfinite(x)) {
    fail("URDF '", source, "': ", where, " = '", text, "' is not a finite number");
  }
  return x;
}

// A triple "x y z", read strictly.
void strictTriple(const char* text, const std::string& where, const std::string& source) {
  if (text == nullptr) return;  // optional (an origin defaults to zero)
  std::istringstream in(text);
  std::string token;
  int n = 0;
  while (in >> token) {
    char* end = nullptr;
    const double x = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(x)) n = -100;
    ++n;
  }
  if (n != 3) fail("URDF '", source, "': ", where, " = '", text, "' is not three finite numbers");
}

// The inertial of a link, checked before urdfdom reads it (urdfdom zeroes an inertial it
// cannot parse and only logs it).
void checkInertialText(const TiXmlElement* link, const std::string& name,
                       const std::string& source) {
  const TiXmlElement* in = link->FirstChildElement("inertial");
  if (in == nullptr) return;
  const std::string at = "link '" + name + "' <inertial>";
  // urdfdom reads the first of each and drops the rest without a word.
  if (in->NextSiblingElement("inertial") != nullptr) {
    fail("URDF '", source, "': link '", name, "' has a second <inertial> (line ",
         in->NextSiblingElement("inertial")->Row(), "); a link has one");
  }
  for (const char* child : {"mass", "inertia", "origin"}) {
    const TiXmlElement* first = in->FirstChildElement(child);
    if (first != nullptr && first->NextSiblingElement(child) != nullptr) {
      fail("URDF '", source, "': ", at, " has a second <", child, "> (line ",
           first->NextSiblingElement(child)->Row(), ")");
    }
  }
  const TiXmlElement* mass = in->FirstChildElement("mass");
  if (mass == nullptr) fail("URDF '", source, "': ", at, " has no <mass>");
  strictNumber(mass->Attribute("value"), at + " <mass value>", source);
  const TiXmlElement* inertia = in->FirstChildElement("inertia");
  if (inertia == nullptr) fail("URDF '", source, "': ", at, " has no <inertia>");
  for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) {
    strictNumber(inertia->Attribute(a), at + " <inertia " + a + ">", source);
  }
  if (const TiXmlElement* origin = in->FirstChildElement("origin")) {
    strictTriple(origin->Attribute("xyz"), at + " <origin xyz>", source);
    strictTriple(origin->Attribute("rpy"), at + " <origin rpy>", source);
  }
}

XmlStructure readStructure(const std::string& xml, const UrdfOptions& options,
                           const std::string& source) {
  detail::checkXmlMarkup(xml, "URDF '" + source + "'");
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    fail("URDF '", source, "': malformed XML at line ", doc.ErrorRow(), ", column ",
         doc.ErrorCol(), ": ", doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) fail("URDF '", source, "': no <robot> element");
  XmlStructure s;
  std::set<std::string> link_names;
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e;
       e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    if (name == nullptr) fail("URDF '", source, "': <link> at line ", e->Row(), " has no name");
    if (!link_names.insert(name).second) {
      fail("URDF '", source, "': link '", name, "' is defined twice (line ", e->Row(), ")");
    }
    if (std::string(name) == "universe") {
      fail("URDF '", source, "': link 'universe' (line ", e->Row(), ") has the name of idmpc's "
           "world frame; rename the link");
    }
    checkInertialText(e, name, source);
    s.links.push_back(name);
  }
  if (s.links.empty()) fail("URDF '", source, "': the robot has no <link>");
  std::set<std::string> joint_names;
  static const std::set<std::string> kKnown = {"revolute", "continuous", "prismatic",
                                               "fixed",    "floating",   "planar"};
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    XmlJoint j;
    j.line = e->Row();
    const char* name = e->Attribute("name");
    const char* type = e->Attribute("type");
    if (name == nullptr) fail("URDF '", source, "': <joint> at line ", j.line, " has no name");
    j.name = name;
    if (j.name == "universe" || (j.name == "root_joint" && options.root == RootJoint::FreeFlyer)) {
      fail("URDF '", source, "': joint '", j.name, "' (line ", j.line, ") has the name idmpc gives ",
           j.name == "universe" ? "the world frame" : "the free-flyer root joint", "; rename the joint");
    }
    if (const TiXmlElement* mimic = e->FirstChildElement("mimic")) {
      j.mimic = true;
      if (mimic->Attribute("offset") != nullptr) {
        j.mimic_offset = strictNumber(mimic->Attribute("offset"),
                                      "joint '" + j.name + "' <mimic offset>", source);
      }
      if (mimic->Attribute("multiplier") != nullptr) {
        strictNumber(mimic->Attribute("multiplier"), "joint '" + j.name + "' <mimic multiplier>", source);
      }
    }
    if (type == nullptr) fail("URDF '", source, "': joint '", j.name, "' has no type");
    j.type = type;
    if (kKnown.count(j.type) == 0) {
      fail("URDF '", source, "': joint '", j.name, "' has unknown type '", j.type,
           "' (known: revolute, continuous, prismatic, fixed, floating, planar)");
    }
    if (j.type == "floating" || j.type == "planar") {
      fail("URDF '", source, "': joint '", j.name, "' has type '", j.type,
           "', which idmpc does not support inside a tree (use a free-flyer root instead)");
    }
    const TiXmlElement* p = e->FirstChildElement("parent");
    const TiXmlElement* c = e->FirstChildElement("child");
    if (p == nullptr || p->Attribute("link") == nullptr) {
      fail("URDF '", source, "': joint '", j.name, "' has no <parent link=...>");
    }
    if (c == nullptr || c->Attribute("link") == nullptr) {
      fail("URDF '", source, "': joint '", j.name, "' has no <child link=...>");
    }
    j.parent = p->Attribute("link");
    j.child = c->Attribute("link");
    if (link_names.count(j.parent) == 0) {
      fail("URDF '", source, "': joint '", j.name, "' names an unknown parent link '", j.parent,
           "'");
    }
    if (link_names.count(j.child) == 0) {
      fail("URDF '", source, "': joint '", j.name, "' names an unknown child link '", j.child,
           "'");
    }
    if (!joint_names.insert(j.name).second) {
      fail("URDF '", source, "': joint '", j.name, "' is defined twice (line ", j.line, ")");
    }
    s.joints.push_back(j);
  }
  return s;
}

// The single root link; throws on several roots, two parents or a loop.
std::string findRoot(const XmlStructure& s, const std::string& source) {
  std::map<std::string, const XmlJoint*> parent_joint;
  for (const XmlJoint& j : s.joints) {
    auto [it, fresh] = parent_joint.emplace(j.child, &j);
    if (!fresh) {
      fail("URDF '", source, "': link '", j.child, "' has two parent joints, '", it->second->name,
           "' and '", j.name, "' (a kinematic loop; idmpc needs a tree)");
    }
  }
  std::vector<std::string> roots;
  for (const std::string& l : s.links) {
    if (parent_joint.count(l) == 0) roots.push_back(l);
  }
  if (roots.size() > 1) {
    std::ostringstream os;
    for (const std::string& r : roots) os << " '" << r << "'";
    fail("URDF '", source, "': several root links (links without a parent joint):", os.str());
  }
  // With one parent per link, a link that cannot reach a root lies on a loop. Each link is
  // walked once: a walk stops at a link already known to reach a root (O(n) in all).
  std::set<std::string> reaches_root;
  for (const std::string& l : s.links) {
    std::vector<std::string> path;
    std::set<std::string> on_path;
    std::string cur = l;
    while (reaches_root.count(cur) == 0) {
      if (!on_path.insert(cur).second) {
        std::ostringstream os;
        size_t start = 0;
        while (path[start] != cur) ++start;
        for (size_t k = start; k < path.size(); ++k) os << (k > start ? " <- " : "") << path[k];
        os << " <- " << cur;
        fail("URDF '", source, "': the joints form a kinematic loop: ", os.str());
      }
      path.push_back(cur);
      const auto it = parent_joint.find(cur);
      if (it == parent_joint.end()) break;  // a root
      cur = it->second->parent;
    }
    reaches_root.insert(path.begin(), path.end());
  }
  if (roots.empty()) fail("URDF '", source, "': no root link");
  return roots.front();
}

SE3 toSE3(const urdf::Pose& pose) {
  const Quat q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return SE3(q.normalized().toRotationMatrix(),
             Vec3(pose.position.x, pose.position.y, pose.position.z));
}

// What the loader reports as odd but usable: printed once, kept in the model, or an error
// under UrdfOptions::strict.
class Warnings {
 public:
  Warnings(Model& model, const UrdfOptions& options, const std::string& source)
      : model_(model), options_(options), source_(source) {}
  template <typename... Args>
  void add(const Args&... args) {
    std::ostringstream os;
    os << "URDF '" << source_ << "': ";
    detail::appendAll(os, args...);
    if (options_.strict) fail(os.str(), " (strict: warnings are errors)");
    if (options_.print_warnings) std::cerr << "idmpc: warning: " << os.str() << "\n";
    model_.load_warnings.push_back(os.str());
  }

 private:
  Model& model_;
  const UrdfOptions& options_;
  const std::string& source_;
};

// Mass below which a link is reported as tiny (a dummy link: docs/conventions.md, "Models and
// URDF").
constexpr double kTinyMass = 1e-4;
// The range of masses (kg) and lengths (m) a file may give; docs/conventions.md, "Models and URDF".
constexpr double kMinMass = 1e-15, kMaxMass = 1e12, kMaxLength = 1e6;

// The link's inertia in its own frame. A negative or non-finite mass is an error; what is odd
// but usable is a warning: a mass under kTinyMass, a massless link with a rotational inertia
// (kept as it is), principal moments that violate the triangle inequality or are negative
// (the merged body is checked after merging, in checkMergedInertias).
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

// The joint's own motion at position q, for a 1-dof joint about or along a unit axis.
SE3 jointMotion(const std::string& type, const Vec3& axis, double q) {
  if (type == "prismatic") return SE3(Mat3::Identity(), q * axis);
  return SE3(Eigen::AngleAxisd(q, axis).toRotationMatrix(), Vec3::Zero());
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
    bMj = bMj * jointMotion(xj.type, axis.normalized(), q);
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
  const JointKind kind = xj.type == "prismatic" ? JointKind::Prismatic : JointKind::Revolute;
  const int b = model.addBody(parent_body, kind, axis, bMj, Y, xj.name, xj.child);
  L.body_links.push_back({xj.child});
  if (joint->limits) setJointLimits(model, xj, *joint->limits, L.source);
  if (joint->safety && joint->limits) setSoftLimits(model, xj, *joint->safety, L.source);
  L.link_body[xj.child] = {b, SE3::Identity()};
}

// Each moving body, with every link merged into it, must have a positive semi-definite
// rotational inertia about its centre of mass (docs/conventions.md, "Models and URDF").
void checkMergedInertias(const Loader& L) {
  const Model& model = L.model;
  for (int i = 1; i < model.nbodies; ++i) {
    const Mat3 Ic = model.inertias[i].inertiaAboutCom();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(Ic);
    const Vec3 l = eig.eigenvalues();
    const double scale = model.inertias[i].I.cwiseAbs().maxCoeff();
    if (l[0] < -1e-10 * scale) {
      std::ostringstream links;
      for (const std::string& name : L.body_links[i - 1]) links << " '" << name << "'";
      fail("URDF '", L.source, "': the moving body '", model.body_names[i], "' (joint '",
           model.joint_names[i], "'; links", links.str(), ") has mass ", model.inertias[i].m,
           " and a rotational inertia that is not positive semi-definite (principal moments ",
           l.transpose(), ")");
    }
  }
}

// Every moving body must carry inertia (a mass, or a massless link's rotational inertia)
// somewhere in its subtree, else M is singular. Bodies come after their parents, so one
// backward sweep sums the subtrees (O(n)).
void checkSubtreeMasses(const Model& model, const std::string& source) {
  std::vector<double> subtree_mass(static_cast<size_t>(model.nbodies), 0.0);
  for (int i = model.nbodies - 1; i > 0; --i) {
    subtree_mass[i] += model.inertias[i].m + model.inertias[i].I.cwiseAbs().sum();
    subtree_mass[model.parents[i]] += subtree_mass[i];
    if (!(subtree_mass[i] > 0.0)) {
      fail("URDF '", source, "': the moving body '", model.body_names[i], "' (joint '",
           model.joint_names[i], "') and its subtree have no mass; the mass matrix would be singular");
    }
  }
}

// The mass matrix must be positive definite, which a mass in every moving subtree does not
// ensure: a free-flyer root without inertia of its own carrying one revolute child, or a
// massless link between two coaxial joints, leaves a direction of motion without inertia.
// The articulated-body pass of ABA (Featherstone, Rigid Body Dynamics Algorithms, sec. 7.3)
// at the neutral configuration finds it in O(n): D_i = S_i^T IA_i S_i of every 1-dof joint
// must be positive relative to the composite inertia S_i^T IC_i S_i it is bounded by, and the
// free-flyer's 6x6 IA must be positive definite. Spatial vectors are linear first; a child's
// 6x6 inertia I enters its parent's frame as X I X^T with X = [[R, 0], [[p]x R, R]] (the
// force transform of liMi = (R, p)); at the neutral configuration liMi is the joint placement.
void checkMassMatrix(const Model& model, const std::string& source) {
  constexpr double kRelative = 1e-10;
  const size_t n = static_cast<size_t>(model.nbodies);
  std::vector<Mat6> IA(n, Mat6::Zero()), IC(n, Mat6::Zero());
  for (size_t i = 1; i < n; ++i) IA[i] = IC[i] = model.inertias[i].matrix();
  for (int i = model.nbodies - 1; i > 0; --i) {
    const JointModel& j = model.joints[i];
    const int p = model.parents[i];
    if (j.nv == 1) {
      const Vec6 S = model.motion_subspace.col(j.idx_v);
      const Vec6 U = IA[i] * S;
      const double D = S.dot(U);
      const double bound = S.dot(IC[i] * S);
      if (!(D > kRelative * bound)) {
        fail("URDF '", source, "': joint '", model.joint_names[i], "' (link '", model.body_names[i],
             "') moves no inertia of its own along its axis (articulated inertia ", D,
             " of at most ", bound, "), so the mass matrix is singular; a link without "
             "<inertial> between two joints of the same axis does this");
      }
      if (p > 0) {
        const Mat6 Ia = IA[i] - U * U.transpose() / D;
        const SE3& X = model.joint_placements[i];
        Mat6 F = Mat6::Zero();
        F.topLeftCorner<3, 3>() = X.R;
        F.bottomRightCorner<3, 3>() = X.R;
        Mat3 P;
        P << 0, -X.p.z(), X.p.y(), X.p.z(), 0, -X.p.x(), -X.p.y(), X.p.x(), 0;
        F.bottomLeftCorner<3, 3>() = P * X.R;
        IA[p] += F * Ia * F.transpose();
        IC[p] += F * IC[i] * F.transpose();
      }
    } else {
      const Eigen::SelfAdjointEigenSolver<Mat6> eig(IA[i], Eigen::EigenvaluesOnly);
      const auto l = eig.eigenvalues();  // ascending
      if (!(l[0] > kRelative * l[5])) {
        fail("URDF '", source, "': the free-flyer root link '", model.body_names[i],
             "' and what it carries have no inertia in some direction of motion (smallest "
             "articulated inertia ", l[0], " of ", l[5], "), so the mass matrix is singular; "
             "give the root link an <inertial> or fix a link with one to it");
      }
    }
  }
}

// The dynamics at the neutral configuration, at rest, must be finite, with a positive
// definite M: huge or denormal numbers pass every check above and still make CRBA or ABA
// overflow (a mass of 1e308, a joint origin at 1e308, a mass of 1e-320). The message names
// the extreme values of the file, one of which is the cause.
void checkNeutralDynamics(const Model& model, const std::string& source) {
  Data data(model);
  const VectorX q = neutralConfiguration(model);
  const VectorX zero = VectorX::Zero(model.nv);
  const char* failed = nullptr;
  if (!rnea(model, data, q, zero, zero).allFinite()) {
    failed = "the gravity torque (RNEA) is not finite";
  } else if (!crba(model, data, q).allFinite()) {
    failed = "the mass matrix (CRBA) is not finite";
  } else if (Eigen::LLT<MatrixX>(data.M.selfadjointView<Eigen::Upper>()).info() != Eigen::Success) {
    failed = "the mass matrix (CRBA) is not positive definite";
  } else if (!aba(model, data, q, zero, zero).allFinite()) {
    failed = "the free fall acceleration (ABA) is not finite";
  }
  if (failed == nullptr) return;
  int heaviest = 1, lightest = 1, farthest = 1;
  for (int i = 1; i < model.nbodies; ++i) {
    const double m = model.inertias[i].m;
    if (m > model.inertias[heaviest].m) heaviest = i;
    if (m > 0.0 && (model.inertias[lightest].m <= 0.0 || m < model.inertias[lightest].m)) lightest = i;
    if (model.joint_placements[i].p.norm() > model.joint_placements[farthest].p.norm()) farthest = i;
  }
  fail("URDF '", source, "': at the neutral configuration ", failed, "; the file's extreme values: "
       "the heaviest body '", model.body_names[heaviest], "' has ", model.inertias[heaviest].m,
       " kg, the lightest '", model.body_names[lightest], "' ", model.inertias[lightest].m,
       " kg, and joint '", model.joint_names[farthest], "' is placed ",
       model.joint_placements[farthest].p.norm(), " m from its parent");
}

}  // namespace

Model loadUrdfFromString(const std::string& xml, const UrdfOptions& options,
                         const std::string& source) {
  if (xml.size() > kMaxUrdfBytes) {
    fail("URDF '", source, "' has ", xml.size(), " bytes, more than the ", kMaxUrdfBytes,
         " the loader reads");
  }
  const XmlStructure s = readStructure(xml, options, source);
  const std::string root = findRoot(s, source);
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

  checkMergedInertias(loader);
  checkSubtreeMasses(model, source);
  checkMassMatrix(model, source);
  checkNeutralDynamics(model, source);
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
