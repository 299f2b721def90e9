#include "idmpc/rbd/reduced_model.hpp"

#include <set>

#include "idmpc/error.hpp"
#include "joint_kernels.hpp"

namespace idmpc {
namespace {

// Whether frame f is one addBody makes for body b (its joint or its link).
bool isBodyFrame(const Model& model, const Frame& f) {
  if (f.body == 0 || !f.placement.R.isIdentity(0.0) || !f.placement.p.isZero(0.0)) return false;
  return (f.kind == FrameKind::Joint && f.name == model.joint_names[f.body]) ||
         (f.kind == FrameKind::Body && f.name == model.body_names[f.body]);
}

}  // namespace

Model lockJoints(const Model& model, const std::vector<std::string>& joint_names,
                 const Eigen::Ref<const VectorX>& q_reference) {
  if (q_reference.size() != model.nq) {
    fail("lockJoints: q_reference has ", q_reference.size(), " entries, the model nq = ", model.nq);
  }
  if (!q_reference.allFinite()) fail("lockJoints: q_reference is not finite");
  std::vector<bool> locked(static_cast<size_t>(model.nbodies), false);
  for (const std::string& name : joint_names) {
    const int i = model.jointIndex(name);
    if (model.joints[i].kind == JointKind::FreeFlyer) {
      fail("lockJoints: joint '", name, "' is a free-flyer; only 1-dof joints can be locked");
    }
    if (locked[i]) fail("lockJoints: joint '", name, "' is named twice");
    locked[i] = true;
  }

  Model reduced;
  reduced.gravity = model.gravity;
  reduced.load_warnings = model.load_warnings;
  // Where each body of `model` went: its body in `reduced` and its frame there (nbMb).
  std::vector<int> new_body(static_cast<size_t>(model.nbodies), 0);
  std::vector<SE3> nbMb(static_cast<size_t>(model.nbodies), SE3::Identity());
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    const int p = model.parents[i];
    const SE3 nbMj = nbMb[p] * model.joint_placements[i];
    if (!locked[i]) {
      new_body[i] = reduced.addBody(new_body[p], j.kind, j.axis, nbMj, model.inertias[i],
                                    model.joint_names[i], model.body_names[i]);
      if (j.nv == 1) {
        reduced.setLimits(model.joint_names[i], model.lower_position_limit[j.idx_q],
                          model.upper_position_limit[j.idx_q], model.velocity_limit[j.idx_v],
                          model.effort_limit[j.idx_v]);
        reduced.setSoftLimits(model.joint_names[i], model.soft_lower_position_limit[j.idx_q],
                              model.soft_upper_position_limit[j.idx_q]);
        if (model.passive_v[j.idx_v]) reduced.setPassive(model.joint_names[i]);
      }
      continue;
    }
    new_body[i] = new_body[p];
    nbMb[i] = nbMj * kernels::jointTransform(j.kind, j.axis, q_reference[j.idx_q]);
    // Mass fixed to the world plays no role in the dynamics.
    if (new_body[i] != 0) reduced.appendInertia(new_body[i], model.inertias[i].transformedBy(nbMb[i]));
    // The joint frame moves with the joint (liMi = placement * X_J(q)): it is fixed at the locked q.
    reduced.addFrame(Frame{model.joint_names[i], new_body[i], nbMb[i], FrameKind::Fixed});
    reduced.addFrame(Frame{model.body_names[i], new_body[i], nbMb[i], FrameKind::Body});
  }
  for (size_t k = 1; k < model.frames.size(); ++k) {
    const Frame& f = model.frames[k];
    if (isBodyFrame(model, f)) continue;
    reduced.addFrame(Frame{f.name, new_body[f.body], nbMb[f.body] * f.placement, f.kind});
  }
  return reduced;
}

namespace {
// The entries of `full_x` (indexed by idx_q and nq, or idx_v and nv, as `offset` and `size`
// pick) of the joints `reduced` kept, in the reduced model's order.
template <typename Offset, typename Size>
VectorX reducedEntries(const Model& full, const Model& reduced, const Eigen::Ref<const VectorX>& full_x,
                       Eigen::Index n, Offset offset, Size size) {
  VectorX x(n);
  for (int i = 1; i < reduced.nbodies; ++i) {
    const JointModel& j = reduced.joints[i];
    x.segment(offset(j), size(j)) = full_x.segment(offset(full.joints[full.jointIndex(reduced.joint_names[i])]), size(j));
  }
  return x;
}
}  // namespace

VectorX reducedConfiguration(const Model& full, const Model& reduced,
                             const Eigen::Ref<const VectorX>& q_full) {
  if (q_full.size() != full.nq) fail("reducedConfiguration: q has ", q_full.size(), " entries, nq = ", full.nq);
  return reducedEntries(full, reduced, q_full, reduced.nq, [](const JointModel& j) { return j.idx_q; },
                        [](const JointModel& j) { return j.nq; });
}

VectorX reducedVelocity(const Model& full, const Model& reduced,
                        const Eigen::Ref<const VectorX>& v_full) {
  if (v_full.size() != full.nv) fail("reducedVelocity: v has ", v_full.size(), " entries, nv = ", full.nv);
  return reducedEntries(full, reduced, v_full, reduced.nv, [](const JointModel& j) { return j.idx_v; },
                        [](const JointModel& j) { return j.nv; });
}

}  // namespace idmpc
