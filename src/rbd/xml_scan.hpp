#pragma once

// A linear scan of an XML text before tinyxml parses it, shared by the URDF and SRDF readers
// (private to idmpc_rbd).

#include <string>

namespace idmpc::detail {

/// Refuses, with an idmpc::Error that starts with `what` (such as "URDF 'robot.urdf'"), a text
/// tinyxml 2.6 could not parse safely: elements nested deeper than 200 levels (tinyxml
/// recurses per level and would overflow the stack), and the constructs that would make it
/// see another depth than this scan (see the comment in xml_scan.cpp).
void checkXmlMarkup(const std::string& xml, const std::string& what);

}  // namespace idmpc::detail
