#include "idmpc/ocp/contact_schedule.hpp"

#include "idmpc/error.hpp"

namespace idmpc {

ContactSchedule::ContactSchedule(const Model& model, const std::vector<Contact>& contacts, int N)
    : N_(N), contacts_(contacts) {
  if (N < 1) fail("ContactSchedule: the number of stages must be at least 1, got ", N);
  for (const Contact& c : contacts_) {
    const int frame = model.frameIndex(c.frame);  // throws, naming the frame, if unknown
    if (model.frames[frame].body == 0) {
      fail("ContactSchedule: contact frame '", c.frame, "' is fixed to the world");
    }
    for (const FrameForce& other : forces_) {
      if (other.frame == frame) fail("ContactSchedule: frame '", c.frame, "' is declared twice");
    }
    offsets_.push_back(dim_);
    forces_.push_back({frame, c.type});
    dim_ += contactDim(c.type);
  }
  const size_t nc = contacts_.size();
  active_.assign(static_cast<size_t>(N) * nc, 1);
  point_refs_.resize(static_cast<size_t>(N) * nc);
  surface_refs_.resize(static_cast<size_t>(N) * nc);
  for (int i = 0; i < N; ++i) {
    for (size_t c = 0; c < nc; ++c) {
      point_refs_[i * nc + c] = contacts_[c].p_ref;
      surface_refs_[i * nc + c] = contacts_[c].M_ref;
    }
  }
}

int ContactSchedule::checkContact(int c) const {
  if (c < 0 || c >= numContacts()) {
    fail("ContactSchedule: contact index ", c, " out of range (", numContacts(), " contacts)");
  }
  return c;
}

size_t ContactSchedule::slot(int stage, int c) const {
  if (stage < 0 || stage >= N_) fail("ContactSchedule: stage ", stage, " out of range (N = ", N_, ")");
  checkContact(c);
  return static_cast<size_t>(stage) * contacts_.size() + static_cast<size_t>(c);
}

void ContactSchedule::checkType(int c, ContactType type, const char* what) const {
  if (contact(c).type != type) {
    fail("ContactSchedule: contact '", contacts_[c].frame, "' is not a ", what, " contact");
  }
}

int ContactSchedule::index(const std::string& frame) const {
  for (size_t c = 0; c < contacts_.size(); ++c) {
    if (contacts_[c].frame == frame) return static_cast<int>(c);
  }
  fail("ContactSchedule: no contact on frame '", frame, "'");
}

void ContactSchedule::setActive(int c, bool on) {
  for (int i = 0; i < N_; ++i) setActive(i, c, on);
}

int ContactSchedule::numActive(int stage) const {
  int n = 0;
  for (int c = 0; c < numContacts(); ++c) n += active(stage, c) ? 1 : 0;
  return n;
}

const Vec3& ContactSchedule::pointReference(int stage, int c) const {
  return point_refs_[slot(stage, c)];
}

void ContactSchedule::setPointReference(int stage, int c, const Vec3& p) {
  checkType(c, ContactType::Point, "point");
  if (!p.allFinite()) fail("ContactSchedule: a non-finite reference for '", contacts_[c].frame, "'");
  point_refs_[slot(stage, c)] = p;
}

const SE3& ContactSchedule::surfaceReference(int stage, int c) const {
  return surface_refs_[slot(stage, c)];
}

void ContactSchedule::setSurfaceReference(int stage, int c, const SE3& M) {
  checkType(c, ContactType::Surface, "surface");
  if (!M.R.allFinite() || !M.p.allFinite()) {
    fail("ContactSchedule: a non-finite reference for '", contacts_[c].frame, "'");
  }
  surface_refs_[slot(stage, c)] = M;
}

void ContactSchedule::setPointReference(int c, const Vec3& p) {
  for (int i = 0; i < N_; ++i) setPointReference(i, c, p);
}

void ContactSchedule::setSurfaceReference(int c, const SE3& M) {
  for (int i = 0; i < N_; ++i) setSurfaceReference(i, c, M);
}

}  // namespace idmpc
