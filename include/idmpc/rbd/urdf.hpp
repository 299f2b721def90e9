#pragma once

#include <string>
#include <vector>

#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// How the root link of a URDF is attached to the world.
enum class RootJoint { Fixed, FreeFlyer };

struct UrdfOptions {
  RootJoint root = RootJoint::Fixed;
  /// Joints without actuators (besides a free-flyer root, which is always passive).
  std::vector<std::string> passive_joints;
};

/// Builds a Model from a URDF file. Moving joints (revolute, continuous, prismatic) become
/// bodies in the order the file lists them (depth-first); fixed joints merge their child
/// link into the parent body and keep the link (and the joint) as a frame. Every bad input
/// throws idmpc::Error naming the element and value: a missing file, malformed XML, no
/// <robot>, no root or several roots, a link with two parents or a loop, an unknown or
/// unsupported joint type, a negative mass, a non-positive-definite inertia.
Model loadUrdf(const std::string& path, const UrdfOptions& options = {});
/// The same from the text of a URDF; `source` names it in messages.
Model loadUrdfFromString(const std::string& xml, const UrdfOptions& options = {},
                         const std::string& source = "<string>");

}  // namespace idmpc
