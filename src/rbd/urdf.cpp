#include "idmpc/rbd/urdf.hpp"

#include <cmath>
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

XmlStructure readStructure(const std::string& xml, const std::string& source) {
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
    s.links.push_back(name);
  }
  if (s.links.empty()) fail("URDF '", source, "': the robot has no <link>");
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
  // With one parent per link, a link that cannot reach a root lies on a loop.
  for (const std::string& l : s.links) {
    std::vector<std::string> path{l};
    std::set<std::string> seen{l};
    std::string cur = l;
    while (parent_joint.count(cur)) {
      cur = parent_joint.at(cur)->parent;
      path.push_back(cur);
      if (!seen.insert(cur).second) {
        std::ostringstream os;
        size_t start = 0;
        while (path[start] != cur) ++start;
        for (size_t k = start; k < path.size(); ++k) os << (k > start ? " <- " : "") << path[k];
        fail("URDF '", source, "': the joints form a kinematic loop: ", os.str());
      }
    }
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
Inertia linkInertia(const urdf::Link& link, const std::string& source) {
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
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
  if (in.mass == 0.0 || eig.eigenvalues().minCoeff() <= 0.0) {
    fail("URDF '", source, "': link '", link.name, "' has mass ", in.mass,
         " and an inertia that is not positive definite (eigenvalues ",
         eig.eigenvalues().transpose(), ")");
  }
  const SE3 lMc = toSE3(in.origin);
  return Inertia::FromMassComInertia(in.mass, lMc.p, lMc.R * I * lMc.R.transpose());
}

}  // namespace

Model loadUrdfFromString(const std::string& xml,
                         const UrdfOptions& options,
                         const std::string& source) {
  const XmlStructure s = readStructure(xml, source);
  const std::string root = findRoot(s, source);

  urdf::ModelInterfaceSharedPtr urdf_model;
  {
    CapturedLog log;
    urdf_model = urdf::parseURDF(xml);
    if (!urdf_model) {
      fail("URDF '", source, "': urdfdom rejected the file: ",
           log.text().empty() ? std::string("no reason given") : log.text());
    }
  }

  Model model;
  // body and placement (bMl) of every link placed so far
  std::map<std::string, std::pair<int, SE3>> link_body;
  {
    const urdf::LinkConstSharedPtr link = urdf_model->getLink(root);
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
    const urdf::JointConstSharedPtr joint = urdf_model->getJoint(xj.name);
    const urdf::LinkConstSharedPtr child = urdf_model->getLink(xj.child);
    const auto [parent_body, bMp] = link_body.at(xj.parent);
    const SE3 bMj = bMp * toSE3(joint->parent_to_joint_origin_transform);
    const Inertia Y = linkInertia(*child, source);
    if (xj.type == "fixed") {
      if (parent_body == 0 && Y.m > 0.0 && options.root == RootJoint::Fixed) {
        // Mass fixed to the world plays no role in the dynamics.
      } else {
        model.appendInertia(parent_body, Y.transformedBy(bMj));
      }
      model.addFrame(Frame{xj.name, parent_body, bMj, FrameKind::Fixed});
      model.addFrame(Frame{xj.child, parent_body, bMj, FrameKind::Fixed});
      link_body[xj.child] = {parent_body, bMj};
    } else {
      const Vec3 axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (!(axis.norm() > 1e-9)) {
        fail("URDF '", source, "': joint '", xj.name, "' has a zero axis");
      }
      const JointKind kind = xj.type == "prismatic" ? JointKind::Prismatic : JointKind::Revolute;
      const int b = model.addBody(parent_body, kind, axis, bMj, Y, xj.name, xj.child);
      if (joint->limits && xj.type != "continuous") {
        const urdf::JointLimits& lim = *joint->limits;
        const double inf = std::numeric_limits<double>::infinity();
        const bool has_range = lim.lower < lim.upper;
        model.setLimits(xj.name, has_range ? lim.lower : -inf, has_range ? lim.upper : inf,
                        lim.velocity > 0.0 ? lim.velocity : inf,
                        lim.effort > 0.0 ? lim.effort : inf);
      } else if (joint->limits) {
        const urdf::JointLimits& lim = *joint->limits;
        const double inf = std::numeric_limits<double>::infinity();
        model.setLimits(xj.name, -inf, inf, lim.velocity > 0.0 ? lim.velocity : inf,
                        lim.effort > 0.0 ? lim.effort : inf);
      }
      link_body[xj.child] = {b, SE3::Identity()};
    }
    pushChildren(xj.child);
  }

  // Every moving body must carry mass somewhere in its subtree, else M is singular.
  for (int i = model.nbodies - 1; i > 0; --i) {
    double m = 0.0;
    for (int k = i; k < model.nbodies; ++k) {
      for (int b = k; b > 0; b = model.parents[b]) {
        if (b == i) {
          m += model.inertias[k].m;
          break;
        }
      }
    }
    if (!(m > 0.0)) {
      fail("URDF '", source, "': the moving body '", model.body_names[i], "' (joint '",
           model.joint_names[i], "') and its subtree have no mass; the mass matrix would be singular");
    }
  }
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
