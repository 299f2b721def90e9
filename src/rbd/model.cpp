#include "idmpc/rbd/model.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "idmpc/error.hpp"

namespace idmpc {

const char* jointKindName(JointKind kind) {
  return enumName(kind, {"revolute", "prismatic", "free-flyer"});
}

Model::Model() {
  parents.push_back(-1);
  joints.emplace_back();
  joints[0].nq = joints[0].nv = 0;
  joint_placements.push_back(SE3::Identity());
  inertias.push_back(Inertia::Zero());
  joint_names.push_back("universe");
  body_names.push_back("universe");
  subtree_end_v.push_back(0);
  frames.push_back(Frame{"universe", 0, SE3::Identity(), FrameKind::Fixed});
}

namespace {

// The joint of a new body at the end of q and v (indices nq, nv), its axis checked and
// normalised.
JointModel makeJoint(JointKind kind, const Vec3& axis, const SE3& parent_body_M_joint,
                     const std::string& joint_name, int nq, int nv) {
  JointModel j;
  j.kind = kind;
  j.idx_q = nq;
  j.idx_v = nv;
  if (kind == JointKind::FreeFlyer) {
    j.nq = 7;
    j.nv = 6;
  } else {
    const double n = axis.norm();
    if (!(n > 1e-9) || !std::isfinite(n)) {
      fail("Model::addBody: joint '", joint_name, "' has a zero or non-finite axis (",
           axis.transpose(), ")");
    }
    j.axis = axis / n;
    for (int k = 0; k < 3; ++k) {
      if (j.axis == Vec3::Unit(k)) j.axis_index = k;
    }
  }
  j.placement_rotation_identity = parent_body_M_joint.R == Mat3::Identity();
  return j;
}

// The per-dof arrays of the model (limits, motion subspace) grown to its new nq, nv for joint j.
void growDofArrays(Model& m, const JointModel& j) {
  auto grow = [](VectorX& x, int n, double value) {
    const Eigen::Index old = x.size();
    x.conservativeResize(n);
    x.tail(n - old).setConstant(value);
  };
  const double inf = std::numeric_limits<double>::infinity();
  grow(m.lower_position_limit, m.nq, -inf);
  grow(m.upper_position_limit, m.nq, inf);
  grow(m.soft_lower_position_limit, m.nq, -inf);
  grow(m.soft_upper_position_limit, m.nq, inf);
  grow(m.velocity_limit, m.nv, inf);
  grow(m.effort_limit, m.nv, inf);
  m.motion_subspace.conservativeResize(6, m.nv);
  if (j.kind == JointKind::FreeFlyer) {
    m.motion_subspace.rightCols<6>().setIdentity();
  } else {
    m.motion_subspace.col(m.nv - 1).setZero();
    if (j.kind == JointKind::Revolute) m.motion_subspace.col(m.nv - 1).tail<3>() = j.axis;
    if (j.kind == JointKind::Prismatic) m.motion_subspace.col(m.nv - 1).head<3>() = j.axis;
  }
}

}  // namespace

int Model::addBody(int parent, JointKind kind, const Vec3& axis, const SE3& parent_body_M_joint,
                   const Inertia& inertia, const std::string& joint_name,
                   const std::string& body_name) {
  if (parent < 0 || parent >= nbodies) {
    fail("Model::addBody: joint '", joint_name, "': parent body index ", parent,
         " out of range [0, ", nbodies, ")");
  }
  if (hasJoint(joint_name)) fail("Model::addBody: a joint named '", joint_name, "' exists");
  if (!(inertia.m >= 0.0) || !std::isfinite(inertia.m) || !inertia.h.allFinite() || !inertia.I.allFinite()) {
    fail("Model::addBody: joint '", joint_name, "': the inertia of body '", body_name,
         "' has a negative or non-finite mass (", inertia.m, ") or a non-finite entry");
  }
  const JointModel j = makeJoint(kind, axis, parent_body_M_joint, joint_name, nq, nv);
  const int id = nbodies++;
  parents.push_back(parent);
  joints.push_back(j);
  joint_placements.push_back(parent_body_M_joint);
  inertias.push_back(inertia);
  joint_names.push_back(joint_name);
  body_names.push_back(body_name);
  nq += j.nq;
  nv += j.nv;

  growDofArrays(*this, j);
  for (int k = 0; k < j.nv; ++k) {
    passive_v.push_back(kind == JointKind::FreeFlyer);
    v_to_body.push_back(id);
  }
  // Bodies are added depth-first: the parent's subtree must reach the end so far (it is the
  // latest body or one of its ancestors); then this body's subtree, and its ancestors', end
  // at nv. O(depth) per body.
  if (parent > 0 && subtree_end_v[parent] != j.idx_v) {
    fail("Model::addBody: joint '", joint_name,
         "' breaks the depth-first order of the tree (add each subtree contiguously)");
  }
  subtree_end_v.push_back(nv);
  for (int b = parent; b > 0; b = parents[b]) subtree_end_v[b] = nv;

  passive_dofs.clear();
  actuated_dofs.clear();
  for (int k = 0; k < nv; ++k) (passive_v[k] ? passive_dofs : actuated_dofs).push_back(k);

  // A joint and its child link may share a name: the two frames coincide.
  frames.push_back(Frame{joint_name, id, SE3::Identity(), FrameKind::Joint});
  frames.push_back(Frame{body_name, id, SE3::Identity(), FrameKind::Body});
  return id;
}

void Model::appendInertia(int body, const Inertia& inertia) {
  if (body < 0 || body >= nbodies) fail("Model::appendInertia: body index ", body, " out of range");
  inertias[body] += inertia;
}

int Model::addFrame(const Frame& frame) {
  for (const Frame& f : frames) {
    if (f.name == frame.name && f.kind == frame.kind) {
      fail("Model::addFrame: a ", frameKindName(frame.kind), " frame named '", frame.name,
           "' exists");
    }
  }
  if (frame.body < 0 || frame.body >= nbodies) {
    fail("Model::addFrame: frame '", frame.name, "': body index ", frame.body, " out of range");
  }
  frames.push_back(frame);
  return static_cast<int>(frames.size()) - 1;
}

void Model::setPassive(const std::string& joint_name) {
  const JointModel& j = joints[jointIndex(joint_name)];
  for (int k = 0; k < j.nv; ++k) passive_v[j.idx_v + k] = true;
  passive_dofs.clear();
  actuated_dofs.clear();
  for (int k = 0; k < nv; ++k) (passive_v[k] ? passive_dofs : actuated_dofs).push_back(k);
}

void Model::setLimits(const std::string& joint_name, double lower, double upper, double velocity,
                      double effort) {
  const JointModel& j = joints[jointIndex(joint_name)];
  if (j.nv != 1) fail("Model::setLimits: joint '", joint_name, "' is not a 1-dof joint");
  if (!(lower <= upper)) {
    fail("Model::setLimits: joint '", joint_name, "': lower limit ", lower, " > upper ", upper);
  }
  if (!(velocity >= 0.0)) {
    fail("Model::setLimits: joint '", joint_name, "': the velocity limit must be >= 0, got ", velocity);
  }
  if (!(effort >= 0.0)) {
    fail("Model::setLimits: joint '", joint_name, "': the effort limit must be >= 0, got ", effort);
  }
  lower_position_limit[j.idx_q] = soft_lower_position_limit[j.idx_q] = lower;
  upper_position_limit[j.idx_q] = soft_upper_position_limit[j.idx_q] = upper;
  velocity_limit[j.idx_v] = velocity;
  effort_limit[j.idx_v] = effort;
}

void Model::setSoftLimits(const std::string& joint_name, double soft_lower, double soft_upper) {
  const JointModel& j = joints[jointIndex(joint_name)];
  if (j.nv != 1) fail("Model::setSoftLimits: joint '", joint_name, "' is not a 1-dof joint");
  const double lo = lower_position_limit[j.idx_q], hi = upper_position_limit[j.idx_q];
  if (!(soft_lower <= soft_upper && soft_lower >= lo && soft_upper <= hi)) {
    fail("Model::setSoftLimits: joint '", joint_name, "': the soft range [", soft_lower, ", ", soft_upper,
         "] is not an interval within the position range [", lo, ", ", hi, "]");
  }
  soft_lower_position_limit[j.idx_q] = soft_lower;
  soft_upper_position_limit[j.idx_q] = soft_upper;
}

double Model::totalMass() const {
  double m = 0.0;
  for (int i = 1; i < nbodies; ++i) m += inertias[i].m;
  return m;
}

bool Model::hasFrame(const std::string& name) const {
  for (const Frame& f : frames) {
    if (f.name == name) return true;
  }
  const size_t at = name.rfind('@');
  if (at == std::string::npos) return false;
  const std::string kind = name.substr(at + 1), base = name.substr(0, at);
  for (const Frame& f : frames) {
    if (f.name == base && kind == frameKindName(f.kind)) return true;
  }
  return false;
}

int Model::frameIndex(const std::string& name, FrameKind kind) const {
  for (size_t k = 0; k < frames.size(); ++k) {
    if (frames[k].name == name && frames[k].kind == kind) return static_cast<int>(k);
  }
  std::ostringstream os;
  os << "unknown " << frameKindName(kind) << " frame '" << name << "'; the model's "
     << frameKindName(kind) << " frames are:";
  for (const Frame& f : frames) {
    if (f.kind == kind) os << " " << f.name;
  }
  throw Error(os.str());
}

int Model::frameIndex(const std::string& name) const {
  // The first frame of the name; any other of that name must coincide with it.
  const auto named = [&name](const Frame& f) { return f.name == name; };
  const auto first_it = std::find_if(frames.begin(), frames.end(), named);
  if (first_it == frames.end()) {
    // name@kind: the frame of that kind.
    const size_t at = name.rfind('@');
    if (at != std::string::npos) {
      const std::string kind = name.substr(at + 1);
      for (FrameKind k : {FrameKind::Body, FrameKind::Joint, FrameKind::Fixed, FrameKind::Operational}) {
        if (kind == frameKindName(k)) return frameIndex(name.substr(0, at), k);
      }
    }
    std::ostringstream os;
    os << "unknown frame '" << name << "'; the model has:";
    for (const Frame& f : frames) os << " " << f.name;
    throw Error(os.str());
  }
  const Frame& first = *first_it;
  const auto coincides = [&first](const Frame& f) {
    return f.body == first.body && f.placement.R.isApprox(first.placement.R, 1e-12) &&
           (f.placement.p - first.placement.p).norm() <= 1e-12;
  };
  bool coincide = true;
  for (auto it = first_it + 1; it != frames.end(); ++it) coincide = coincide && (!named(*it) || coincides(*it));
  if (coincide) return static_cast<int>(first_it - frames.begin());
  std::ostringstream os;
  os << "frame name '" << name << "' is ambiguous: it names";
  std::ostringstream choices;
  bool more = false;
  for (const Frame& f : frames) {
    if (!named(f)) continue;
    os << (more ? ", " : " ") << "a " << frameKindName(f.kind) << " frame on body '" << body_names[f.body] << "'";
    choices << (more ? " or '" : " '") << name << "@" << frameKindName(f.kind) << "'";
    more = true;
  }
  os << ", which do not coincide; choose one as" << choices.str() << " (frameIndex(name, FrameKind) in C++)";
  throw Error(os.str());
}

bool Model::hasJoint(const std::string& name) const {
  for (int i = 1; i < nbodies; ++i) {
    if (joint_names[i] == name) return true;
  }
  return false;
}

int Model::jointIndex(const std::string& name) const {
  for (int i = 1; i < nbodies; ++i) {
    if (joint_names[i] == name) return i;
  }
  std::ostringstream os;
  os << "unknown joint '" << name << "'; the model has:";
  for (int i = 1; i < nbodies; ++i) os << " " << joint_names[i];
  throw Error(os.str());
}

const char* frameKindName(FrameKind k) {
  return enumName(k, {"body", "joint", "fixed", "operational"});
}

// ", q in [lo, hi] (soft [..]), |v| <= .., |u| <= ..", "none" for infinite bounds.
void Model::describeLimits(std::ostream& os, int iq, int iv) const {
  auto bound = [&os](double x) -> std::ostream& {
    if (std::isinf(x)) return os << "none";
    return os << x;
  };
  const double lo = lower_position_limit[iq], hi = upper_position_limit[iq];
  os << "; limits: q ";
  if (std::isinf(lo) && std::isinf(hi)) {
    os << "none";
  } else {
    os << "[" << lo << ", " << hi << "]";
    const double slo = soft_lower_position_limit[iq], shi = soft_upper_position_limit[iq];
    if (slo != lo || shi != hi) os << " (soft [" << slo << ", " << shi << "])";
  }
  os << ", |v| <= ";
  bound(velocity_limit[iv]) << ", |u| <= ";
  bound(effort_limit[iv]);
}

std::string Model::describe() const {
  std::ostringstream os;
  os << std::setprecision(6);
  os << "nq = " << nq << ", nv = " << nv << ", bodies = " << nbodies - 1
     << ", actuated dofs = " << nactuated() << ", passive dofs = " << npassive() << "\n";
  os << "total mass = " << totalMass() << " kg, gravity = " << gravity.transpose() << "\n";
  os << "tree (body: joint type [axis] q/v indices, mass):\n";
  for (int i = 1; i < nbodies; ++i) {
    int depth = 0;
    for (int b = parents[i]; b > 0; b = parents[b]) ++depth;
    const JointModel& j = joints[i];
    os << "  " << std::string(2 * depth, ' ') << body_names[i] << ": " << joint_names[i] << " "
       << jointKindName(j.kind);
    if (j.kind != JointKind::FreeFlyer) os << " [" << j.axis.transpose() << "]";
    os << " q[" << j.idx_q << ":" << j.idx_q + j.nq << ") v[" << j.idx_v << ":" << j.idx_v + j.nv
       << ")";
    if (passive_v[j.idx_v]) os << " passive";
    os << ", " << inertias[i].m << " kg";
    if (j.nv == 1) describeLimits(os, j.idx_q, j.idx_v);
    os << "\n";
  }
  os << "passive joints:";
  bool any = false;
  for (int i = 1; i < nbodies; ++i) {
    if (passive_v[joints[i].idx_v]) {
      os << " " << joint_names[i];
      any = true;
    }
  }
  os << (any ? "\n" : " none\n");
  os << "frames (" << frames.size() << "):\n";
  for (const Frame& f : frames) {
    os << "  " << f.name << " (" << frameKindName(f.kind) << ", on " << body_names[f.body];
    if (!f.placement.p.isZero() || !f.placement.R.isIdentity()) {
      os << ", at [" << f.placement.p.transpose() << "]";
    }
    os << ")\n";
  }
  return os.str();
}

}  // namespace idmpc
