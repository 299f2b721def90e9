#include "idmpc/rbd/urdf.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "idmpc/error.hpp"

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
};

// The structure of the document, read with tinyxml before urdfdom sees it, so that every
// structural error can name its element and line.
struct XmlStructure {
  std::vector<std::string> links;
  std::vector<XmlJoint> joints;  // document order
};

// The nesting depth of the elements, by a linear scan (tinyxml parses recursively, so a
// deeply nested document would overflow the stack before it could be refused).
constexpr int kMaxXmlDepth = 200;

void checkNesting(const std::string& xml, const std::string& source) {
  int depth = 0;
  for (size_t k = 0; k < xml.size(); ++k) {
    if (xml[k] != '<') continue;
    if (xml.compare(k, 4, "<!--") == 0) {  // comments may hold '<'
      const size_t end = xml.find("-->", k + 4);
      if (end == std::string::npos) return;  // tinyxml reports it
      k = end + 2;
      continue;
    }
    const char next = k + 1 < xml.size() ? xml[k + 1] : '\0';
    if (next == '?' || next == '!') continue;
    if (next == '/') {
      --depth;
      continue;
    }
    const size_t close = xml.find('>', k);
    if (close == std::string::npos) return;
    if (xml[close - 1] != '/' && ++depth > kMaxXmlDepth) {
      fail("URDF '", source, "': elements nested deeper than ", kMaxXmlDepth, " levels");
    }
    k = close;
  }
}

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

XmlStructure readStructure(const std::string& xml, const std::string& source) {
  checkNesting(xml, source);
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
    if (link_names.count(j.name) != 0) {
      fail("URDF '", source, "': joint '", j.name, "' has the name of a link; idmpc keeps a "
           "frame for every joint and link, so their names must differ");
    }
    if (e->FirstChildElement("mimic") != nullptr) {
      fail("URDF '", source, "': joint '", j.name, "' has a <mimic> element, which idmpc does "
           "not support (it would couple two coordinates); model the pair as one joint");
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

// The link's inertia in its own frame; checks mass and positive definiteness.
// A point mass (zero inertia) is allowed on a link attached by a fixed joint: it merges into
// its parent.
Inertia linkInertia(const urdf::Link& link, const std::string& source,
                    bool point_mass_allowed = false) {
  if (!link.inertial) return Inertia::Zero();
  const urdf::Inertial& in = *link.inertial;
  if (!std::isfinite(in.mass) || in.mass < 0.0) {
    fail("URDF '", source, "': link '", link.name, "' has a negative or non-finite mass (",
         in.mass, ")");
  }
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) fail("URDF '", source, "': link '", link.name, "' has a non-finite inertia");
  if (in.mass == 0.0 && I.isZero(0.0)) return Inertia::Zero();
  if (in.mass == 0.0) {
    fail("URDF '", source, "': link '", link.name, "' has mass 0 but a non-zero inertia; a "
         "rotational inertia needs a mass");
  }
  if (!I.isZero(0.0) || !point_mass_allowed) {
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
    const Vec3 l = eig.eigenvalues();  // ascending
    if (l.minCoeff() <= 0.0) {
      fail("URDF '", source, "': link '", link.name, "' has mass ", in.mass,
           " and an inertia that is not positive definite (principal moments ", l.transpose(),
           ")", point_mass_allowed ? "" : "; a point mass is allowed only on a fixed joint");
    }
    // A rigid body's principal moments satisfy the triangle inequality I1 + I2 >= I3.
    if (l[0] + l[1] < l[2] * (1.0 - 1e-9)) {
      fail("URDF '", source, "': link '", link.name, "' has principal moments of inertia ",
           l.transpose(), " that violate the triangle inequality (", l[0], " + ", l[1], " < ",
           l[2], "): no rigid body has them");
    }
  }
  const SE3 lMc = toSE3(in.origin);
  if (!lMc.p.allFinite() || !lMc.R.allFinite()) {
    fail("URDF '", source, "': link '", link.name, "' has a non-finite inertial origin");
  }
  return Inertia::FromMassComInertia(in.mass, lMc.p, lMc.R * I * lMc.R.transpose());
}

// urdfdom's model of the file; any warning or error it reports is an error.
urdf::ModelInterfaceSharedPtr parseWithUrdfdom(const std::string& xml, const std::string& source) {
  CapturedLog log;
  urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(xml);
  if (!urdf_model) {
    fail("URDF '", source, "': urdfdom rejected the file: ",
         log.text().empty() ? std::string("no reason given") : log.text());
  }
  // urdfdom reads on after some errors (an inertial it cannot parse is zeroed): every
  // warning or error it reports about the file is an error here.
  if (!log.text().empty()) fail("URDF '", source, "': ", log.text());
  return urdf_model;
}

// The body and placement (bMl) of every link placed so far.
using LinkBodies = std::map<std::string, std::pair<int, SE3>>;

// The root link: a free-flyer body or a frame on the world.
void addRootLink(Model& model, const urdf::ModelInterface& urdf_model, const std::string& root,
                 const UrdfOptions& options, const std::string& source, LinkBodies& link_body) {
  const urdf::LinkConstSharedPtr link = urdf_model.getLink(root);
  const Inertia Y = linkInertia(*link, source);
  if (options.root == RootJoint::FreeFlyer) {
    const int b = model.addBody(0, JointKind::FreeFlyer, Vec3::Zero(), SE3::Identity(), Y,
                                "root_joint", root);
    link_body[root] = {b, SE3::Identity()};
  } else {
    model.addFrame(Frame{root, 0, SE3::Identity(), FrameKind::Fixed});
    link_body[root] = {0, SE3::Identity()};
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

// One joint and its child link: a fixed joint merges the child into the parent body
// (docs/conventions.md, "Models and URDF"), a moving one adds a body.
void addJoint(Model& model, const urdf::ModelInterface& urdf_model, const XmlJoint& xj,
              const UrdfOptions& options, const std::string& source, LinkBodies& link_body) {
  const urdf::JointConstSharedPtr joint = urdf_model.getJoint(xj.name);
  const urdf::LinkConstSharedPtr child = urdf_model.getLink(xj.child);
  const auto [parent_body, bMp] = link_body.at(xj.parent);
  const SE3 bMj = bMp * toSE3(joint->parent_to_joint_origin_transform);
  const Inertia Y = linkInertia(*child, source, xj.type == "fixed");
  if (xj.type == "fixed") {
    if (parent_body == 0 && Y.m > 0.0 && options.root == RootJoint::Fixed) {
      // Mass fixed to the world plays no role in the dynamics.
    } else {
      model.appendInertia(parent_body, Y.transformedBy(bMj));
    }
    model.addFrame(Frame{xj.name, parent_body, bMj, FrameKind::Fixed});
    model.addFrame(Frame{xj.child, parent_body, bMj, FrameKind::Fixed});
    link_body[xj.child] = {parent_body, bMj};
    return;
  }
  const Vec3 axis(joint->axis.x, joint->axis.y, joint->axis.z);
  if (!(axis.norm() > 1e-9)) {
    fail("URDF '", source, "': joint '", xj.name, "' has a zero axis");
  }
  const JointKind kind = xj.type == "prismatic" ? JointKind::Prismatic : JointKind::Revolute;
  const int b = model.addBody(parent_body, kind, axis, bMj, Y, xj.name, xj.child);
  if (joint->limits) setJointLimits(model, xj, *joint->limits, source);
  link_body[xj.child] = {b, SE3::Identity()};
}

// Every moving body must carry mass somewhere in its subtree, else M is singular. Bodies
// come after their parents, so one backward sweep sums the subtrees (O(n)).
void checkSubtreeMasses(const Model& model, const std::string& source) {
  std::vector<double> subtree_mass(static_cast<size_t>(model.nbodies), 0.0);
  for (int i = model.nbodies - 1; i > 0; --i) {
    subtree_mass[i] += model.inertias[i].m;
    subtree_mass[model.parents[i]] += subtree_mass[i];
    if (!(subtree_mass[i] > 0.0)) {
      fail("URDF '", source, "': the moving body '", model.body_names[i], "' (joint '",
           model.joint_names[i], "') and its subtree have no mass; the mass matrix would be singular");
    }
  }
}

}  // namespace

Model loadUrdfFromString(const std::string& xml, const UrdfOptions& options,
                         const std::string& source) {
  const XmlStructure s = readStructure(xml, source);
  const std::string root = findRoot(s, source);
  const urdf::ModelInterfaceSharedPtr urdf_model = parseWithUrdfdom(xml, source);

  Model model;
  LinkBodies link_body;
  addRootLink(model, *urdf_model, root, options, source, link_body);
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
    addJoint(model, *urdf_model, xj, options, source, link_body);
    pushChildren(xj.child);
  }

  checkSubtreeMasses(model, source);
  for (const std::string& name : options.passive_joints) {
    if (!model.hasJoint(name)) {
      fail("URDF '", source, "': passive joint '", name, "' is not a moving joint of the model");
    }
    model.setPassive(name);
  }
  return model;
}

Model loadUrdf(const std::string& path, const UrdfOptions& options) {
  std::ifstream in(path);
  if (!in) fail("URDF file '", path, "' cannot be opened (missing or unreadable)");
  std::stringstream ss;
  ss << in.rdbuf();
  return loadUrdfFromString(ss.str(), options, path);
}

}  // namespace idmpc
