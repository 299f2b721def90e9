#pragma once

// The structure of a URDF document, its links and joints, read with tinyxml before urdfdom sees
// the text, so that every structural error can name its element and line (private to
// idmpc_rbd, for urdf.cpp).

#include <string>
#include <vector>

#include "idmpc/rbd/urdf.hpp"

namespace idmpc::detail {

struct XmlJoint {
  std::string name, type, parent, child;
  int line = 0;
  bool mimic = false;  // has a <mimic> element
  double mimic_offset = 0.0;
};

struct XmlStructure {
  std::vector<std::string> links;
  std::vector<XmlJoint> joints;  // document order
};

/// The links and joints of the URDF text `xml`, checked: idmpc::Error ("URDF '<source>': ...")
/// for malformed markup, no <robot> or no <link>, a link or joint without a name, defined twice
/// or with a name idmpc gives its own frames, an unknown or unsupported joint type, a missing or
/// unknown parent or child link, a second <inertial> (or <mass>, ...) and a number of an
/// <inertial> or <mimic> that is not finite.
XmlStructure readStructure(const std::string& xml, const UrdfOptions& options, const std::string& source);

/// The single root link; throws on several roots, two parents or a loop.
std::string findRoot(const XmlStructure& s, const std::string& source);

}  // namespace idmpc::detail
