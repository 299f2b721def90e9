#pragma once

#include <string>
#include <vector>

#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// How the root link of a URDF is attached to the world.
enum class RootJoint { Fixed, FreeFlyer };

/// What the loader does with a joint that has a <mimic> element (a coupled gripper or finger).
enum class MimicJoints {
  Lock,         // fixed at its reference position, offset + multiplier * 0, within its range
  Independent,  // an ordinary joint of its own
};

struct UrdfOptions {
  RootJoint root = RootJoint::Fixed;
  /// Joints without actuators (besides a free-flyer root, which is always passive).
  std::vector<std::string> passive_joints;
  MimicJoints mimic = MimicJoints::Lock;
  /// Every warning is an error.
  bool strict = false;
  /// Each warning is printed once to stderr ("idmpc: warning: ...") as well as kept in
  /// Model::load_warnings.
  bool print_warnings = true;
};

/// The largest URDF file the loader reads.
constexpr size_t kMaxUrdfBytes = size_t{64} << 20;

/// Builds a Model from a URDF file (docs/conventions.md, "Models and URDF"). Moving joints
/// (revolute, continuous, prismatic) become bodies in the order the file lists them
/// (depth-first); fixed joints merge their child link into the parent body and keep the link
/// (a body frame) and the joint (a fixed frame). The merged bodies are then checked.
///
/// Errors (idmpc::Error naming the element and value) for what would lose or corrupt data: a
/// missing, oversized or unreadable file, malformed XML, no <robot>, no root or several roots,
/// a link with two parents or a loop, an unknown or unsupported joint type, an unparsable or
/// non-finite number, a second <inertial> or <mass>, a negative mass, a merged body whose
/// inertia is not positive semi-definite, a mass matrix that is singular or not finite.
/// Warnings (Model::load_warnings) for what is odd but usable: principal moments that violate
/// the triangle inequality, a link inertia that is not positive semi-definite before merging,
/// a massless link with a rotational inertia, a mass under 1e-4 kg, a locked mimic joint, a
/// visual, collision or material urdfdom could not read.
Model loadUrdf(const std::string& path, const UrdfOptions& options = {});
/// The same from the text of a URDF; `source` names it in messages.
Model loadUrdfFromString(const std::string& xml, const UrdfOptions& options = {},
                         const std::string& source = "<string>");

}  // namespace idmpc
