#include "idmpc/sim/mjcf_generator.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "idmpc/error.hpp"

namespace idmpc {
namespace {

// MuJoCo 2.2.2 refuses a moving body whose mass or a principal moment is below mjMINVAL =
// 1e-15. Such a body gets these fractions of the model's largest mass and principal moment,
// and at least the absolute bound (docs/conventions.md, "Generated MuJoCo models").
constexpr double kBoundRelative = 1e-12;
constexpr double kBoundAbsolute = 1e-13;
// Rounding, relative to the largest principal moment: a negative moment or a violation of
// the triangle inequality this small is closed; a larger one is an error.
constexpr double kRounding = 1e-9;
// The foot contacts: torsional and rolling friction as models/anymal/anymal.xml.
constexpr const char* kFrictionTorsionRolling = " 0.005 0.0001";

// The shortest decimal text that reads back as x (std::to_chars: no locale).
std::string number(double x) {
  if (x == 0.0) return "0";  // also -0
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, r.ptr);
}

std::string vector3(const Vec3& x) {
  return number(x[0]) + " " + number(x[1]) + " " + number(x[2]);
}

// The rotation R as MuJoCo's quaternion, w x y z, with w >= 0.
std::string quaternion(const Mat3& R) {
  Quat q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  return number(q.w()) + " " + number(q.x()) + " " + number(q.y()) + " " + number(q.z());
}

// pos and quat attributes of a placement, each left out when it is MuJoCo's default.
std::string placementAttributes(const SE3& M) {
  std::string s;
  if (!M.p.isZero(0.0)) s += " pos=\"" + vector3(M.p) + "\"";
  if (!M.R.isIdentity(0.0)) s += " quat=\"" + quaternion(M.R) + "\"";
  return s;
}

// The text of an XML attribute value.
std::string escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The one place a foot's frame is looked up by name.
int footFrame(const Model& model, const MjcfFoot& foot, size_t k) {
  try {
    return model.frameIndex(foot.frame);
  } catch (const Error& e) {
    fail("generateMjcf: options.feet[", k, "]: ", e.what());
  }
}

// A body's <inertial>: mass, centre of mass and the principal moments of the rotational
// inertia about it, about principal axes, all in body axes. MuJoCo keeps exactly these
// (body_mass, body_ipos, body_inertia, body_iquat); a fullinertia would instead go through
// MuJoCo's own iterative decomposition, which rounds at up to ~1e-10 relative (7e-11 measured
// on the odd model's mass matrix) and can fail its own positivity and triangle checks for a
// rod or a plate.
struct Inertial {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Vec3 moments = Vec3::Zero();
  Mat3 axes = Mat3::Identity();  // a rotation: its columns are the principal axes
};

Inertial decompose(const Model& model, int i) {
  const Inertia& Y = model.inertias[i];
  const std::string& name = model.body_names[i];
  if (!std::isfinite(Y.m) || Y.m < 0.0 || !Y.h.allFinite() || !Y.I.allFinite()) {
    fail("generateMjcf: body '", name, "': the mass must be finite and >= 0 and the inertia ",
         "finite, got mass ", Y.m);
  }
  if (Y.m == 0.0 && !Y.h.isZero(0.0)) {
    fail("generateMjcf: body '", name, "': a first moment (", Y.h.transpose(),
         ") without mass has no MuJoCo inertial");
  }
  Inertial in;
  in.mass = Y.m;
  in.com = Y.com();
  const Mat3 Ic = Y.inertiaAboutCom();
  const Mat3 I = 0.5 * (Ic + Ic.transpose());
  if (Mat3(I.diagonal().asDiagonal()) == I) {
    in.moments = I.diagonal();  // already principal in body axes: no rotation written
  } else {
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
    in.moments = eig.eigenvalues();
    in.axes = eig.eigenvectors();
    if (in.axes.determinant() < 0.0) in.axes.col(2) *= -1.0;
  }
  if (in.moments.minCoeff() < -kRounding * in.moments.cwiseAbs().maxCoeff()) {
    fail("generateMjcf: body '", name, "': the inertia about the centre of mass is not positive ",
         "semi-definite (principal moments ", in.moments.transpose(), ")");
  }
  in.moments = in.moments.cwiseMax(0.0);
  return in;
}

// Raises a mass or principal moment under the bound to the bound, and closes a rounding-size
// triangle-inequality violation (MuJoCo requires A + B >= C).
void bound(Inertial& in, double mass_bound, double moment_bound, const std::string& name) {
  in.mass = std::max(in.mass, mass_bound);
  Vec3& d = in.moments;
  d = d.cwiseMax(moment_bound);
  Eigen::Index c = 0;
  d.maxCoeff(&c);
  const double others = d[(c + 1) % 3] + d[(c + 2) % 3];
  if (others < d[c]) {
    if (d[c] - others > kRounding * d[c]) {
      fail("generateMjcf: body '", name, "': the principal moments ", d.transpose(),
           " break the triangle inequality A + B >= C, which MuJoCo requires");
    }
    d[c] = others;
  }
}

std::vector<Inertial> inertials(const Model& model) {
  std::vector<Inertial> all(model.nbodies);
  double largest_mass = 0.0, largest_moment = 0.0;
  for (int i = 1; i < model.nbodies; ++i) {
    all[i] = decompose(model, i);
    largest_mass = std::max(largest_mass, all[i].mass);
    largest_moment = std::max(largest_moment, all[i].moments.maxCoeff());
  }
  const double mass_bound = std::max(kBoundRelative * largest_mass, kBoundAbsolute);
  const double moment_bound = std::max(kBoundRelative * largest_moment, kBoundAbsolute);
  for (int i = 1; i < model.nbodies; ++i) {
    bound(all[i], mass_bound, moment_bound, model.body_names[i]);
  }
  return all;
}

void checkOptions(const MjcfOptions& options) {
  if (!(options.timestep > 0.0) || !std::isfinite(options.timestep)) {
    fail("generateMjcf: options.timestep must be finite and > 0, got ", options.timestep);
  }
  if (!(options.friction > 0.0) || !std::isfinite(options.friction)) {
    fail("generateMjcf: options.friction must be finite and > 0, got ", options.friction);
  }
  for (size_t k = 0; k < options.feet.size(); ++k) {
    const MjcfFoot& foot = options.feet[k];
    if (foot.shape == MjcfFoot::Shape::Sphere &&
        (!(foot.radius > 0.0) || !std::isfinite(foot.radius))) {
      fail("generateMjcf: options.feet[", k, "] ('", foot.frame,
           "'): the sphere radius must be finite and > 0, got ", foot.radius);
    }
    if (foot.shape == MjcfFoot::Shape::Box &&
        (!(foot.box_half_size.minCoeff() > 0.0) || !foot.box_half_size.allFinite() || !foot.offset.allFinite())) {
      fail("generateMjcf: options.feet[", k, "] ('", foot.frame,
           "'): the box half sizes must be finite and > 0 and its offset finite, got ", foot.box_half_size.transpose(),
           " at ", foot.offset.transpose());
    }
  }
}

void checkModel(const Model& model) {
  const size_t n = static_cast<size_t>(model.nbodies);
  if (n < 1 || model.parents.size() != n || model.joints.size() != n ||
      model.joint_placements.size() != n || model.inertias.size() != n ||
      model.joint_names.size() != n || model.body_names.size() != n ||
      model.effort_limit.size() != model.nv || model.passive_v.size() != size_t(model.nv) ||
      model.lower_position_limit.size() != model.nq ||
      model.upper_position_limit.size() != model.nq) {
    fail("generateMjcf: the model's per-body or per-dof vectors do not match nbodies = ", n,
         ", nq = ", model.nq, ", nv = ", model.nv);
  }
  if (!model.gravity.allFinite()) {
    fail("generateMjcf: the gravity must be finite, got ", model.gravity.transpose());
  }
  std::set<std::string> joints, bodies;
  for (int i = 1; i < model.nbodies; ++i) {
    const std::string& joint = model.joint_names[i];
    const std::string& body = model.body_names[i];
    if (joint.empty() || !joints.insert(joint).second) {
      fail("generateMjcf: joint ", i, " has an empty or repeated name '", joint, "'");
    }
    if (body.empty() || body == "world" || !bodies.insert(body).second) {
      fail("generateMjcf: body ", i, " has an empty, repeated or reserved name '", body, "'");
    }
    const JointModel& j = model.joints[i];
    if (j.kind == JointKind::FreeFlyer) {
      const SE3& M = model.joint_placements[i];
      if (model.parents[i] != 0) {
        fail("generateMjcf: free-flyer '", joint, "' is not a child of the world; MuJoCo's free ",
             "joints are");
      }
      if (!M.p.isZero(0.0) || !M.R.isIdentity(0.0)) {
        fail("generateMjcf: free-flyer '", joint, "' has a placement in the world (p = ",
             M.p.transpose(), "); a MuJoCo free joint's qpos is the body's world placement, so it ",
             "must be the identity");
      }
    }
  }
}

// The joint of body i: a hinge or slide about its axis, or a free joint.
void writeJoint(std::ostream& os, const std::string& pad, const Model& model, int i) {
  const JointModel& j = model.joints[i];
  const std::string name = escaped(model.joint_names[i]);
  if (j.kind == JointKind::FreeFlyer) {
    os << pad << "<freejoint name=\"" << name << "\"/>\n";
    return;
  }
  const double lower = model.lower_position_limit[j.idx_q];
  const double upper = model.upper_position_limit[j.idx_q];
  os << pad << "<joint name=\"" << name << "\" type=\""
     << (j.kind == JointKind::Revolute ? "hinge" : "slide") << "\" axis=\"" << vector3(j.axis)
     << "\"";
  if (std::isfinite(lower) && std::isfinite(upper)) {
    os << " limited=\"true\" range=\"" << number(lower) << " " << number(upper) << "\"";
  } else {
    os << " limited=\"false\"";
  }
  os << "/>\n";
}

void writeInertial(std::ostream& os, const std::string& pad, const Inertial& in) {
  os << pad << "<inertial pos=\"" << vector3(in.com) << "\" mass=\"" << number(in.mass) << "\"";
  if (!in.axes.isIdentity(0.0)) os << " quat=\"" << quaternion(in.axes) << "\"";
  os << " diaginertia=\"" << vector3(in.moments) << "\"/>\n";
}

void writeFoot(std::ostream& os,
               const std::string& pad,
               const Model& model,
               const MjcfFoot& foot,
               int frame,
               double friction) {
  const Frame& f = model.frames[frame];
  const std::string name = escaped(f.name);
  const std::string where = placementAttributes(f.placement);
  os << pad << "<geom name=\"" << name << "\"";
  const std::string shape_where = placementAttributes(f.placement * SE3(Mat3::Identity(), foot.offset));
  if (foot.shape == MjcfFoot::Shape::Sphere) {
    os << " type=\"sphere\" size=\"" << number(foot.radius) << "\"";
  } else {
    os << " type=\"box\" size=\"" << vector3(foot.box_half_size) << "\"";
  }
  os << shape_where << " friction=\"" << number(friction) << kFrictionTorsionRolling
     << "\" condim=\"3\" rgba=\"0.1 0.1 0.1 1\"/>\n";
  os << pad << "<site name=\"" << name << "\"" << where << " size=\"0.01\" rgba=\"1 0 0 1\"/>\n";
}

struct Tree {
  std::vector<std::vector<int>> children;  // per body, ascending
  std::vector<std::vector<int>> feet;      // per body: indices into options.feet
  std::vector<int> foot_frames;            // per foot: its frame
  std::vector<Inertial> inertials;         // per body
};

void writeBody(std::ostream& os,
               const Model& model,
               const MjcfOptions& options,
               const Tree& tree,
               int i,
               int depth) {
  const std::string pad(2 * depth, ' '), inner(2 * depth + 2, ' ');
  os << pad << "<body name=\"" << escaped(model.body_names[i]) << "\""
     << placementAttributes(model.joint_placements[i]) << ">\n";
  writeJoint(os, inner, model, i);
  writeInertial(os, inner, tree.inertials[i]);
  for (const int k : tree.feet[i]) {
    writeFoot(os, inner, model, options.feet[k], tree.foot_frames[k], options.friction);
  }
  for (const int c : tree.children[i]) writeBody(os, model, options, tree, c, depth + 1);
  os << pad << "</body>\n";
}

// The bodies' children and feet, checked (each foot on a moving body, once, and not named as
// the floor), and the bodies' inertials.
Tree makeTree(const Model& model, const MjcfOptions& options) {
  Tree tree;
  tree.children.resize(model.nbodies);
  tree.feet.resize(model.nbodies);
  for (int i = 1; i < model.nbodies; ++i) tree.children[model.parents[i]].push_back(i);
  std::set<std::string> sites;
  for (size_t k = 0; k < options.feet.size(); ++k) {
    const int frame = footFrame(model, options.feet[k], k);
    const Frame& f = model.frames[frame];
    if (f.body == 0) {
      fail("generateMjcf: options.feet[", k, "]: frame '", f.name,
           "' is on the world, not on a moving body");
    }
    if (!sites.insert(f.name).second) {
      fail("generateMjcf: options.feet[", k, "]: frame '", f.name, "' is already a foot");
    }
    if (options.floor && f.name == "floor") {
      fail("generateMjcf: options.feet[", k, "]: a foot frame may not be called 'floor', the ",
           "floor plane's name");
    }
    tree.foot_frames.push_back(frame);
    tree.feet[f.body].push_back(static_cast<int>(k));
  }
  tree.inertials = inertials(model);
  return tree;
}

// A motor for every actuated 1-dof joint, limited to its effort limit when it has one.
void writeActuators(std::ostream& os, const Model& model) {
  std::ostringstream motors;
  for (int i = 1; i < model.nbodies; ++i) {
    const JointModel& j = model.joints[i];
    if (j.nv != 1 || model.passive_v[j.idx_v]) continue;
    const std::string name = escaped(model.joint_names[i]);
    const double effort = model.effort_limit[j.idx_v];
    motors << "    <motor name=\"" << name << "\" joint=\"" << name << "\" gear=\"1\"";
    if (effort > 0.0 && std::isfinite(effort)) {
      const std::string range = number(-effort) + " " + number(effort);
      motors << " ctrllimited=\"true\" ctrlrange=\"" << range << "\" forcelimited=\"true\" "
             << "forcerange=\"" << range << "\"";
    } else {
      motors << " ctrllimited=\"false\" forcelimited=\"false\"";
    }
    motors << "/>\n";
  }
  if (!motors.str().empty()) os << "  <actuator>\n" << motors.str() << "  </actuator>\n";
}

}  // namespace

std::string generateMjcf(const Model& model, const MjcfOptions& options) {
  checkOptions(options);
  checkModel(model);
  const Tree tree = makeTree(model, options);

  std::ostringstream os;
  os << "<!-- Written by idmpc::generateMjcf from an idmpc Model (docs/conventions.md,\n"
     << "     \"Generated MuJoCo models\"): body frames are joint frames, only the feet\n"
     << "     collide. -->\n";
  os << "<mujoco model=\"" << escaped(options.model_name) << "\">\n";
  os << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  os << "  <option timestep=\"" << number(options.timestep) << "\" gravity=\""
     << vector3(model.gravity) << "\" integrator=\"Euler\" cone=\"elliptic\" impratio=\"100\"/>\n";
  os << "  <worldbody>\n";
  if (options.floor) {
    os << "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" friction=\""
       << number(options.friction) << kFrictionTorsionRolling
       << "\" condim=\"3\" rgba=\"0.3 0.4 0.5 1\"/>\n";
  }
  for (const int c : tree.children[0]) writeBody(os, model, options, tree, c, 2);
  os << "  </worldbody>\n";

  writeActuators(os, model);
  os << "</mujoco>\n";
  return os.str();
}

MjcfOptions mjcfOptionsFor(const RobotDescription& robot) {
  constexpr double kSoleHalfThickness = 0.005;
  MjcfOptions options;
  options.model_name = robot.name;
  for (const RobotFoot& foot : robot.feet) {
    if (foot.kind == FootKind::Point) {
      options.feet.push_back(MjcfFoot::sphere(foot.name, foot.radius));
    } else {
      options.feet.push_back(MjcfFoot::box(foot.name,
                                           Vec3(0.5 * foot.sole_length, 0.5 * foot.sole_width, kSoleHalfThickness),
                                           Vec3(0.0, 0.0, kSoleHalfThickness)));
    }
  }
  return options;
}

}  // namespace idmpc
