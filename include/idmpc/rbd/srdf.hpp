#pragma once

#include <map>
#include <string>
#include <vector>

#include "idmpc/rbd/model.hpp"
#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

/// A named configuration of a group (SRDF <group_state name group>): the values of its
/// joints, one per 1-dof joint (rad or m), seven for a free-flyer (x y z qx qy qz qw).
struct SrdfGroupState {
  std::string name;
  std::string group;
  std::map<std::string, std::vector<double>> joint_values;  // by joint name
};

/// A pair of links whose collision checks are switched off (SRDF <disable_collisions>), and
/// the reason the file gives ("Adjacent", "Never", "Default"; "" when it gives none).
struct SrdfDisabledCollision {
  std::string link1, link2, reason;
};

/// What idmpc reads of an SRDF (docs/conventions.md, "SRDF"): the robot's name, the group
/// states and the disabled collision pairs, in file order. The other elements (groups,
/// virtual and passive joints, end effectors) are not read.
struct Srdf {
  std::string source;  // the path it was read from, or the source given with the text
  std::string robot;   // <robot name>, "" if the file gives none
  std::vector<SrdfGroupState> group_states;
  std::vector<SrdfDisabledCollision> disabled_collisions;

  bool hasGroupState(const std::string& name) const;
  /// The state called `name`; throws idmpc::Error listing the states if there is none.
  const SrdfGroupState& groupState(const std::string& name) const;
};

/// The largest SRDF file or text read, in bytes (64 MiB).
constexpr std::size_t kMaxSrdfBytes = std::size_t{64} << 20;

/// Reads an SRDF file. Every bad input throws idmpc::Error naming the element and the value:
/// a missing, unreadable or empty file, a file over kMaxSrdfBytes, malformed XML, elements nested
/// deeper than 200 levels, no <robot>, a <group_state> without name or group or a name used
/// twice, a <joint> without name or value or listed twice in a state, a value that is not a
/// list of finite numbers (each read whole: "1.5x" is refused), a <disable_collisions>
/// without link1 or link2.
Srdf readSrdf(const std::string& path);
/// The same from the text of an SRDF; `source` names it in messages.
Srdf readSrdfFromString(const std::string& xml, const std::string& source = "<string>");

/// The configuration q (model.nq) of the group state `state_name`: the neutral configuration
/// (rbd/configuration.hpp) with the state's joint values written in.
///  * A joint the model does not have (a joint the model locked or never had) is skipped and
///    its name appended to `skipped` when given.
///  * "root_joint" names the model's free-flyer root (body 1), whatever the model calls it.
///  * A joint needs as many values as its nq: one for a revolute or prismatic joint, seven
///    (x y z qx qy qz qw) for a free-flyer, whose quaternion must have unit norm to within
///    1e-3 (values printed to four digits pass) and is normalised.
///  * A 1-dof value outside the joint's position range is an idmpc::Error naming the joint, the
///    value and the range, and so is an unknown state name (the message lists the states).
VectorX groupStateConfiguration(const Model& model, const Srdf& srdf,
                                const std::string& state_name,
                                std::vector<std::string>* skipped = nullptr);

}  // namespace idmpc
