#pragma once

// A linear scan of an XML text before tinyxml parses it, shared by the URDF and SRDF readers
// (private to idmpc_rbd).

#include <cstddef>
#include <string>

namespace idmpc::detail {

/// Refuses, with an idmpc::Error that starts with `what` (such as "URDF 'robot.urdf'"), a text
/// tinyxml 2.6 could not parse safely: elements nested deeper than 200 levels (tinyxml
/// recurses per level and would overflow the stack), and the constructs that would make it
/// see another depth than this scan (see the comment in xml_scan.cpp).
void checkXmlMarkup(const std::string& xml, const std::string& what);

/// The text of an XML file of `kind` ("URDF", "SRDF"), read in blocks so that a file over
/// `max_bytes` (or a device without end such as /dev/zero) is refused after max_bytes + 1 bytes.
/// idmpc::Error naming the file for a folder, a file that cannot be opened or read, one over
/// the limit, or an empty one.
std::string readXmlFile(const std::string& path, const char* kind, size_t max_bytes);

}  // namespace idmpc::detail
