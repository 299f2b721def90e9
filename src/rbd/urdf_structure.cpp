#include "urdf_structure.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include <tinyxml.h>

#include "idmpc/error.hpp"
#include "xml_scan.hpp"

namespace idmpc::detail {
namespace {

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

// The <link> elements, in document order: each named once, none 'universe', each with a
// well-formed <inertial> or none.
void readLinks(const TiXmlElement* robot, const std::string& source, std::vector<std::string>& links,
               std::set<std::string>& link_names) {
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
    links.push_back(name);
  }
  if (links.empty()) fail("URDF '", source, "': the robot has no <link>");
}

// The <mimic> of joint j, when it has one, with its numbers read strictly.
void readMimic(const TiXmlElement* e, XmlJoint& j, const std::string& source) {
  const TiXmlElement* mimic = e->FirstChildElement("mimic");
  if (mimic == nullptr) return;
  j.mimic = true;
  if (mimic->Attribute("offset") != nullptr) {
    j.mimic_offset = strictNumber(mimic->Attribute("offset"),
                                  "joint '" + j.name + "' <mimic offset>", source);
  }
  if (mimic->Attribute("multiplier") != nullptr) {
    strictNumber(mimic->Attribute("multiplier"), "joint '" + j.name + "' <mimic multiplier>", source);
  }
}

// One <joint> element: its name, a supported type, and a parent and a child among the links.
XmlJoint readJoint(const TiXmlElement* e, const UrdfOptions& options, const std::set<std::string>& link_names,
                   const std::string& source) {
  static const std::set<std::string> kKnown = {"revolute", "continuous", "prismatic",
                                               "fixed",    "floating",   "planar"};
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
  readMimic(e, j, source);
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
  return j;
}

}  // namespace

XmlStructure readStructure(const std::string& xml, const UrdfOptions& options,
                           const std::string& source) {
  checkXmlMarkup(xml, "URDF '" + source + "'");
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
  readLinks(robot, source, s.links, link_names);
  std::set<std::string> joint_names;
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    XmlJoint j = readJoint(e, options, link_names, source);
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

}  // namespace idmpc::detail
