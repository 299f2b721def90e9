#pragma once

// A robot file: one short YAML file that says how to load a robot and where it touches the
// ground (docs/robot_file.md). Paths in it are relative to the file.
//
//   name: go1
//   urdf: go1.urdf
//   srdf: go1.srdf          # optional
//   standing: standing      # a group_state of the SRDF, or a list of nq numbers
//   root: floating          # floating (a free-flyer, the default) or fixed
//   locked: []              # joints locked at the standing configuration
//   mimic: lock             # lock (the default) or independent
//   strict: false           # warnings are errors
//   effort_limits: {FL_hip_joint: 23.7}
//   feet:
//     - {frame: FL_foot, radius: 0.02}
//     - {name: LF_contact, frame: LF_FOOT, offset: [0, 0, 0.02325], radius: 0.031}
//     - {frame: left_sole_link, kind: surface, sole: [0.2, 0.1]}

#include <string>
#include <vector>

#include "idmpc/rbd/model.hpp"
#include "idmpc/rbd/urdf.hpp"

namespace idmpc {

enum class FootKind { Point, Surface };

/// A foot: the frame the controller's contact acts at. A point foot is the centre of a contact
/// sphere of `radius`; a surface foot the centre of a rectangular sole of `sole` = (length
/// along the frame's x, width along its y), its plane the frame's xy plane.
struct RobotFoot {
  std::string name;  // the contact frame (the model has it: given, or added at frame + offset)
  FootKind kind = FootKind::Point;
  double radius = 0.0;
  double sole_length = 0.0, sole_width = 0.0;
};

/// A robot as its file describes it.
struct RobotDescription {
  std::string name;
  std::string path;        // the robot file
  std::string urdf_path;   // resolved
  std::string srdf_path;   // resolved, "" when none
  Model model;             // locked joints removed, contact frames added
  VectorX q_standing;      // the standing configuration, lowest foot on the ground (z = 0)
  double standing_height = 0.0;  // the root body's height above the ground when standing
  std::vector<RobotFoot> feet;
  std::vector<std::string> locked_joints;
  std::vector<std::string> srdf_states;  // the SRDF's group states, "" when none

  /// A readable summary: the model, the feet and the standing height.
  std::string describe() const;
};

/// Reads a robot file. Every bad input is an idmpc::Error naming the file, the key (and line)
/// and the value: an unknown key, no urdf, a foot frame the model lacks, a
/// radius or sole size that is not positive and finite, an effort limit for an unknown joint,
/// a standing state the SRDF lacks or a standing q of the wrong size. `strict` (or the file's
/// own `strict: true`) makes every loader warning an error.
RobotDescription loadRobotFile(const std::string& path, bool strict = false);

/// Whether a model specification names a robot file (ends in .yaml or .yml).
bool isRobotFile(const std::string& spec);

}  // namespace idmpc
