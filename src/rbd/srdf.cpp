#include "idmpc/rbd/srdf.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>

#include <tinyxml.h>

#include "idmpc/error.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "xml_scan.hpp"

namespace idmpc {
namespace {

// A text for a message: at most 60 characters of it.
std::string shown(const std::string& text) {
  return text.size() <= 60 ? text : text.substr(0, 57) + "...";
}

// A joint's value attribute: one or more finite numbers separated by white space, each token
// read whole (std::from_chars: no locale, no hexadecimal; one leading '+' is allowed).
std::vector<double> jointValues(const char* text, const std::string& where) {
  std::vector<double> values;
  std::istringstream in(text);
  std::string token;
  while (in >> token) {
    const char* first = token.c_str();
    const char* last = first + token.size();
    if (*first == '+' && first + 1 < last && first[1] != '-' && first[1] != '+') ++first;
    double x = 0.0;
    const auto [end, ec] = std::from_chars(first, last, x);
    if (ec != std::errc() || end != last || !std::isfinite(x)) {
      fail(where, ": '", shown(token), "' is not a finite number");
    }
    values.push_back(x);
  }
  if (values.empty()) fail(where, ": the value is empty");
  return values;
}

// An attribute, or nullptr when it is missing or empty.
const char* attribute(const TiXmlElement* e, const char* name) {
  const char* a = e->Attribute(name);
  return a != nullptr && a[0] != '\0' ? a : nullptr;
}

SrdfGroupState readGroupState(const TiXmlElement* e, const Srdf& srdf, const std::string& source) {
  const char* name = attribute(e, "name");
  if (name == nullptr) {
    fail("SRDF '", source, "': <group_state> at line ", e->Row(), " has no name");
  }
  if (srdf.hasGroupState(name)) {
    fail("SRDF '", source, "': group_state '", name, "' is defined twice (line ", e->Row(), ")");
  }
  const char* group = attribute(e, "group");
  if (group == nullptr) {
    fail("SRDF '", source, "': group_state '", name, "' (line ", e->Row(), ") has no group");
  }
  SrdfGroupState state{name, group, {}};
  const std::string in = "SRDF '" + source + "': group_state '" + state.name + "'";
  for (const TiXmlElement* j = e->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    const char* joint = attribute(j, "name");
    if (joint == nullptr) fail(in, ": <joint> at line ", j->Row(), " has no name");
    const char* value = attribute(j, "value");
    if (value == nullptr) {
      fail(in, ": <joint name=\"", joint, "\"> at line ", j->Row(), " has no value");
    }
    std::ostringstream where;
    where << in << ": <joint name=\"" << joint << "\" value=\"" << shown(value) << "\"> at line "
          << j->Row();
    if (!state.joint_values.emplace(joint, jointValues(value, where.str())).second) {
      fail(in, ": joint '", joint, "' is listed twice (line ", j->Row(), ")");
    }
  }
  return state;
}

SrdfDisabledCollision readDisabledCollision(const TiXmlElement* e, const std::string& source) {
  const char* link1 = attribute(e, "link1");
  const char* link2 = attribute(e, "link2");
  if (link1 == nullptr || link2 == nullptr) {
    fail("SRDF '", source, "': <disable_collisions> at line ", e->Row(), " has no ",
         link1 == nullptr ? "link1" : "link2");
  }
  const char* reason = e->Attribute("reason");
  return SrdfDisabledCollision{link1, link2, reason != nullptr ? reason : ""};
}

}  // namespace

bool Srdf::hasGroupState(const std::string& name) const {
  return std::any_of(group_states.begin(), group_states.end(),
                     [&](const SrdfGroupState& s) { return s.name == name; });
}

const SrdfGroupState& Srdf::groupState(const std::string& name) const {
  for (const SrdfGroupState& s : group_states) {
    if (s.name == name) return s;
  }
  std::ostringstream os;
  os << "SRDF '" << source << "': no group_state '" << name << "'; ";
  if (group_states.empty()) {
    os << "the file has none";
  } else {
    os << "the states are:";
    for (const SrdfGroupState& s : group_states) os << " " << s.name;
  }
  throw Error(os.str());
}

Srdf readSrdfFromString(const std::string& xml, const std::string& source) {
  if (xml.size() > kMaxSrdfBytes) {
    fail("SRDF '", source, "' has ", xml.size(), " bytes, more than the ", kMaxSrdfBytes,
         " (64 MiB) idmpc reads");
  }
  detail::checkXmlMarkup(xml, "SRDF '" + source + "'");
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    // tinyxml gives no location (row 0) for some errors, such as an empty document.
    std::ostringstream at;
    if (doc.ErrorRow() > 0) at << " at line " << doc.ErrorRow() << ", column " << doc.ErrorCol();
    fail("SRDF '", source, "': malformed XML", at.str(), ": ", doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) fail("SRDF '", source, "': no <robot> element");
  Srdf srdf;
  srdf.source = source;
  if (const char* name = robot->Attribute("name")) srdf.robot = name;
  for (const TiXmlElement* e = robot->FirstChildElement("group_state"); e != nullptr;
       e = e->NextSiblingElement("group_state")) {
    srdf.group_states.push_back(readGroupState(e, srdf, source));
  }
  for (const TiXmlElement* e = robot->FirstChildElement("disable_collisions"); e != nullptr;
       e = e->NextSiblingElement("disable_collisions")) {
    srdf.disabled_collisions.push_back(readDisabledCollision(e, source));
  }
  return srdf;
}

Srdf readSrdf(const std::string& path) {
  return readSrdfFromString(detail::readXmlFile(path, "SRDF", kMaxSrdfBytes), path);
}

VectorX groupStateConfiguration(const Model& model, const Srdf& srdf,
                                const std::string& state_name,
                                std::vector<std::string>* skipped) {
  const SrdfGroupState& state = srdf.groupState(state_name);
  VectorX q = neutralConfiguration(model);
  std::vector<std::string> written(static_cast<size_t>(model.nbodies));  // the SRDF name per body
  for (const auto& [name, values] : state.joint_values) {
    int body = 0;
    if (model.hasJoint(name)) {
      body = model.jointIndex(name);
    } else if (name == "root_joint" && model.hasFreeFlyerRoot()) {
      body = 1;
    }
    if (body == 0) {
      if (skipped != nullptr) skipped->push_back(name);
      continue;
    }
    const std::string where =
        "SRDF '" + srdf.source + "': group_state '" + state.name + "': joint '" + name + "'";
    if (!written[static_cast<size_t>(body)].empty()) {
      fail(where, " and joint '", written[static_cast<size_t>(body)],
           "' both name the model's joint '", model.joint_names[body], "'");
    }
    written[static_cast<size_t>(body)] = name;
    const JointModel& j = model.joints[body];
    if (static_cast<int>(values.size()) != j.nq) {
      fail(where, " has ", values.size(), " values; the model's ", jointKindName(j.kind),
           " joint '", model.joint_names[body], "' takes ", j.nq);
    }
    if (j.kind == JointKind::FreeFlyer) {
      // x y z qx qy qz qw, the layout of q (docs/conventions.md, "Joints and configuration").
      const Eigen::Map<const Eigen::Vector4d> quaternion(values.data() + 3);
      const double norm = quaternion.norm();
      if (!(std::abs(norm - 1.0) <= 1e-3)) {
        fail(where, " has the quaternion (", quaternion.transpose(), ") of norm ", norm,
             "; it must have unit norm (to within 1e-3)");
      }
      q.segment<3>(j.idx_q) = Eigen::Map<const Vec3>(values.data());
      q.segment<4>(j.idx_q + 3) = quaternion / norm;
    } else {
      const double x = values[0];
      const double lower = model.lower_position_limit[j.idx_q];
      const double upper = model.upper_position_limit[j.idx_q];
      if (!(x >= lower && x <= upper)) {
        fail(where, " = ", x, " is outside its position range [", lower, ", ", upper, "]");
      }
      q[j.idx_q] = x;
    }
  }
  return q;
}

}  // namespace idmpc
