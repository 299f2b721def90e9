#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "idmpc/spatial/fwd.hpp"
#include "idmpc/spatial/inertia.hpp"
#include "idmpc/spatial/motion.hpp"
#include "idmpc/spatial/se3.hpp"

namespace idmpc {

/// The closed set of moving joint types. Fixed joints never reach a Model: the loaders
/// merge their child bodies into the parent and keep their frames as operational frames.
///
/// Every type here has a constant motion subspace S in the child (joint) frame:
///  - Revolute:  nq = nv = 1, S = (0, axis), q is the angle.
///  - Prismatic: nq = nv = 1, S = (axis, 0), q is the displacement.
///  - FreeFlyer: nq = 7 (x y z qx qy qz qw), nv = 6 (linear, angular in the local frame), S = I.
enum class JointKind { Revolute, Prismatic, FreeFlyer };

const char* jointKindName(JointKind kind);

struct JointModel {
  JointKind kind = JointKind::Revolute;
  Vec3 axis = Vec3::UnitZ();  // unit axis in the joint frame (Revolute, Prismatic)
  int idx_q = 0;              // first index of the joint in q
  int idx_v = 0;              // first index of the joint in v
  int nq = 1;
  int nv = 1;
  int axis_index = -1;                      // 0, 1, 2 when axis is +x, +y, +z exactly
  bool placement_rotation_identity = false;  // parentMjoint has no rotation
};

/// What a frame marks: a link (a moving body's own link, or a link merged into a body through
/// a fixed joint), a moving joint, a fixed joint, or a frame a user added. A joint and a link
/// may share a name; their frames then differ in kind (docs/conventions.md, "Frames").
enum class FrameKind { Body, Joint, Fixed, Operational };

const char* frameKindName(FrameKind kind);

struct Frame {
  std::string name;
  int body = 0;                    // the moving body the frame is attached to (0: the world)
  SE3 placement = SE3::Identity();  // bMf: the frame in its body's frame
  FrameKind kind = FrameKind::Operational;
};

/// The kinematic tree and inertial parameters of a rigid-body system. Body 0 is the world
/// ("universe"); body i > 0 is moved by joint i relative to body parents[i] < i. A Model is
/// built once (by loadUrdf, the chain builder, or addBody/addFrame) and then only read.
class Model {
 public:
  Model();

  /// Appends a body moved by a joint. `parent_body_M_joint` places the joint frame in the
  /// parent body's frame; `inertia` is the body's spatial inertia in the joint frame.
  /// Returns the new body index. Throws idmpc::Error on a bad parent or axis.
  int addBody(int parent, JointKind kind, const Vec3& axis, const SE3& parent_body_M_joint,
              const Inertia& inertia, const std::string& joint_name, const std::string& body_name);
  /// Adds inertia (in the body's frame) to body i, e.g. a link merged through a fixed joint.
  void appendInertia(int body, const Inertia& inertia);
  /// Adds a frame; returns its index. Throws idmpc::Error if a frame of the same name and kind
  /// exists, or the body does not.
  int addFrame(const Frame& frame);
  /// Marks the joint named `joint_name` passive (no actuator). Throws if unknown.
  void setPassive(const std::string& joint_name);
  /// Sets the limits of a 1-dof joint: the position range [lower, upper] (infinite for
  /// none), the speed |v| <= velocity and the torque |u| <= effort (infinite for none). The
  /// soft position range becomes the same range. Throws idmpc::Error for an unknown or
  /// multi-dof joint, lower > upper, a NaN, or a negative velocity or effort.
  void setLimits(const std::string& joint_name, double lower, double upper, double velocity,
                 double effort);
  /// Sets the soft position range of a 1-dof joint (URDF <safety_controller>), which must lie
  /// within its position range. Throws idmpc::Error otherwise.
  void setSoftLimits(const std::string& joint_name, double soft_lower, double soft_upper);

  // Sizes.
  int nq = 0;       // configuration dimension
  int nv = 0;       // tangent (velocity) dimension
  int nbodies = 1;  // including the world, body 0

  // The tree, indexed by body (entry 0 is the world and unused).
  std::vector<int> parents;
  std::vector<JointModel> joints;
  std::vector<SE3> joint_placements;  // parentMjoint
  std::vector<Inertia> inertias;      // in the body (joint) frame
  std::vector<std::string> joint_names;
  std::vector<std::string> body_names;
  std::vector<int> subtree_end_v;     // one past the last v index of body i's subtree
  std::vector<int> v_to_body;         // the body moved by each v index
  Matrix6X motion_subspace;           // S of every joint in its own frame, 6 x nv

  // Limits and actuation, per v index (position limits per q index).
  VectorX lower_position_limit;
  VectorX upper_position_limit;
  VectorX soft_lower_position_limit;  // within the position range; equal to it unless set
  VectorX soft_upper_position_limit;
  VectorX velocity_limit;
  VectorX effort_limit;
  std::vector<bool> passive_v;  // true for each v index without an actuator
  std::vector<int> passive_dofs;  // the v indices with passive_v true, ascending
  std::vector<int> actuated_dofs; // the others

  std::vector<Frame> frames;
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);
  /// What the loader found odd but usable (each also printed once to stderr when loaded).
  std::vector<std::string> load_warnings;

  int npassive() const { return static_cast<int>(passive_dofs.size()); }
  int nactuated() const { return nv - npassive(); }
  bool hasFreeFlyerRoot() const {
    return nbodies > 1 && joints[1].kind == JointKind::FreeFlyer && parents[1] == 0;
  }
  double totalMass() const;

  /// Whether frameIndex(name) finds a frame (it may still be ambiguous).
  bool hasFrame(const std::string& name) const;
  /// Index of the frame called `name`. When frames of several kinds share the name, they must
  /// coincide (same body and placement; the first is returned), or the lookup is ambiguous and
  /// throws idmpc::Error naming the candidates. `name@kind` (kind: body, joint, fixed,
  /// operational) chooses one, unless a frame is literally called so. Throws idmpc::Error
  /// naming the frame (and the choices) if there is none.
  int frameIndex(const std::string& name) const;
  /// Index of the frame called `name` of the given kind; throws idmpc::Error if none.
  int frameIndex(const std::string& name, FrameKind kind) const;
  bool hasJoint(const std::string& name) const;
  /// Body index of the joint called `name`; throws idmpc::Error if unknown.
  int jointIndex(const std::string& name) const;

  /// A readable description: the tree with each joint's limits, sizes, passive joints,
  /// mass, frames.
  std::string describe() const;

 private:
  void describeLimits(std::ostream& os, int iq, int iv) const;
};

}  // namespace idmpc
