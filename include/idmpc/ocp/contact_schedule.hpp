#pragma once

// Which contacts are active at each stage of the horizon, and where (docs/stage_model.md,
// contact schedule). The contacts a problem may use are declared once, at construction; per
// stage each is active or not and has its own reference, so a foot can lift off at stage 7
// and land at stage 14 somewhere else. The decision vector keeps a slot for every declared
// contact at every stage (fixed dimensions, as C/GMRES needs); an inactive slot applies no
// force and its variables are pinned to zero by its rows (f_c = 0, eta_c = 0). Changing the
// schedule or a reference between updates allocates nothing.

#include <vector>

#include "idmpc/ocp/constraints.hpp"
#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/model.hpp"
#include "idmpc/spatial/se3.hpp"

namespace idmpc {

class ContactSchedule {
 public:
  ContactSchedule() = default;
  /// Every contact active at every stage, at the reference its Contact gives. Throws
  /// idmpc::Error for an unknown frame, a frame fixed to the world, or N < 1.
  ContactSchedule(const Model& model, const std::vector<Contact>& contacts, int N);

  int numStages() const { return N_; }
  int numContacts() const { return static_cast<int>(contacts_.size()); }
  /// Entries of f (and of eta) over all declared contacts: 3 per point, 6 per surface contact.
  int dim() const { return dim_; }
  /// Offset of contact c inside a stage's f (and eta).
  int offset(int c) const { return offsets_.at(static_cast<size_t>(checkContact(c))); }
  /// The index of the contact on frame `frame` (throws if none).
  int index(const std::string& frame) const;
  const Contact& contact(int c) const { return contacts_.at(static_cast<size_t>(checkContact(c))); }
  /// The frames and force types for RNEA, in declaration order.
  const std::vector<FrameForce>& frameForces() const { return forces_; }

  bool active(int stage, int c) const { return active_[slot(stage, c)] != 0; }
  void setActive(int stage, int c, bool on) { active_[slot(stage, c)] = on ? 1 : 0; }
  /// The same for every stage.
  void setActive(int c, bool on);
  /// The number of active contacts at a stage.
  int numActive(int stage) const;

  /// A point contact's reference position p_ref (world) at a stage.
  const Vec3& pointReference(int stage, int c) const;
  void setPointReference(int stage, int c, const Vec3& p);
  /// A surface contact's reference placement M_ref at a stage.
  const SE3& surfaceReference(int stage, int c) const;
  void setSurfaceReference(int stage, int c, const SE3& M);
  /// The same reference at every stage.
  void setPointReference(int c, const Vec3& p);
  void setSurfaceReference(int c, const SE3& M);

  /// Touch-down constraints (docs/walking.md, "The touch-down constraint"), off by default.
  /// When on, a point contact inactive at stage i and active at stage i + 1 lands at knot
  /// i + 1 at rest: stage i imposes pdot(q_{i+1}, v_{i+1}) = 0 in its slot's rows instead of
  /// pinning f_c (Newton's linearisation, InverseDynamicsStage::linearize).
  void setTouchdownConstraints(bool on) { touchdown_ = on; }
  bool touchdownConstraints() const { return touchdown_; }
  bool touchdown(int stage, int c) const {
    return touchdown_ && stage + 1 < N_ && contacts_[static_cast<size_t>(checkContact(c))].type == ContactType::Point &&
           !active(stage, c) && active(stage + 1, c);
  }

 private:
  int checkContact(int c) const;
  size_t slot(int stage, int c) const;
  void checkType(int c, ContactType type, const char* what) const;

  int N_ = 0, dim_ = 0;
  bool touchdown_ = false;
  std::vector<Contact> contacts_;
  std::vector<FrameForce> forces_;
  std::vector<int> offsets_;
  std::vector<char> active_;       // [stage * nc + c]
  std::vector<Vec3> point_refs_;   // [stage * nc + c], used by point contacts
  std::vector<SE3> surface_refs_;  // [stage * nc + c], used by surface contacts
};

}  // namespace idmpc
