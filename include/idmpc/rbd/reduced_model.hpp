#pragma once

#include <string>
#include <vector>

#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc {

/// The model with the named 1-dof joints locked at their positions in `q_reference` (nq, a
/// configuration of `model`), as Pinocchio's buildReducedModel: each locked body merges, with
/// its inertia and frames, into its parent at the locked placement, and its children hang from
/// the parent. The locked joint's frame becomes a fixed frame and its link a body frame. The
/// reduced model's RNEA and CRBA equal the full model's with the locked joints held at
/// q_reference (zero velocity and acceleration), restricted to the remaining dofs.
/// Everything else carries over: the order of the remaining bodies, limits, passive joints,
/// gravity, operational frames and load warnings. Throws idmpc::Error for an unknown name, a
/// name given twice, a free-flyer joint, or a q_reference of the wrong size or not finite.
Model lockJoints(const Model& model, const std::vector<std::string>& joint_names,
                 ConstVecRef q_reference);

/// The reduced q (or v) of a full q (or v): the entries of the joints `reduced` kept, for a
/// model made by lockJoints from `full` (joints matched by name).
VectorX reducedConfiguration(const Model& full, const Model& reduced, ConstVecRef q_full);
VectorX reducedVelocity(const Model& full, const Model& reduced, ConstVecRef v_full);

}  // namespace idmpc
