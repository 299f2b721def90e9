#pragma once

#include <string>

#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// The paper's planar chain: n revolute joints about the y axis in series, each link 1 m
/// long along its local z, 0.1 m x 0.1 m in section, 1 kg, uniform (a box). At q = 0 the
/// chain points straight up (+z) and gravity is -z, so angles are from the upward vertical.
/// The last `n_passive` joints (tip side) are passive. Joints are "joint1".."jointN", bodies
/// "link1".."linkN", and a frame "tip" sits at the end of the last link. 1 <= n <= 10,000
/// (idmpc::Error beyond: docs/conventions.md, "Models and URDF").
Model buildChain(int n, int n_passive = 0);

/// The directory of idmpc's model files: $IDMPC_MODEL_DIR if set, else the source tree's
/// models/ when it exists, else the installed share/idmpc/models.
std::string modelDirectory();

/// A model by name: "chain:N" or "chain:N:P" (buildChain), "arm" (the four-link arm with a
/// passive tip joint, chain:4:1), "anymal" (models/anymal/anymal.urdf on a free-flyer),
/// "odd" (models/test/odd_joints.urdf), a path to a URDF file (fixed base; append
/// "@floating" for a free-flyer root), or a robot file (.yaml: its model, rbd/robot_file.hpp).
/// `strict` makes every loader warning an error. Throws idmpc::Error on an unknown name.
Model loadModel(const std::string& spec, bool strict = false);

}  // namespace idmpc
