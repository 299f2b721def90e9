#pragma once

// An MJCF (MuJoCo 2.2.2) text written from an idmpc Model alone, so that any model, not only
// those with a hand-written MJCF, can run on MujocoSim (docs/conventions.md, "Generated MuJoCo
// models"). No meshes are needed: the rigid-body model is all MuJoCo's dynamics read, and the
// only geoms are the contact shapes at the feet the caller names.
//
// What the text holds:
//  - one nested <body> per moving body, named model.body_names[i], placed by
//    model.joint_placements[i] in its parent (pos, quat w x y z), so that MuJoCo's body frame
//    is idmpc's joint frame; its <joint> is named model.joint_names[i]: a hinge or a slide
//    about the joint's axis, with its position range when both ends are finite, or a
//    <freejoint> for a free-flyer child of the world (whose placement must be the identity,
//    because a free joint's qpos is the body's placement in the world);
//  - the body's <inertial>: mass, centre of mass and the principal moments (diaginertia) and
//    axes (quat, left out when the body axes are principal) of the rotational inertia about
//    the centre of mass, in body axes: what MuJoCo stores, so nothing is rounded on the way
//    (a fullinertia goes through MuJoCo's own decomposition, which rounds at ~1e-10);
//  - no damping, armature, friction loss or joint stiffness, and no geom but the feet, so that
//    with contacts disabled MuJoCo's M(q) and h(q, v) are idmpc's;
//  - <compiler angle="radian" inertiafromgeom="false"/>, the option's timestep and gravity,
//    integrator Euler, cone elliptic, impratio 100 (as models/anymal/anymal.xml);
//  - one <motor> per actuated 1-dof joint (model.passive_v false), named after the joint, with
//    ctrlrange and forcerange +-model.effort_limit when it is finite and positive;
//  - for each foot, a sphere or box geom and a <site> named after the frame, both at the
//    frame's placement on its body (frames[k].placement), and a floor plane at z = 0.
//
// Massless bodies. MuJoCo 2.2.2's compiler refuses a moving body whose mass, or any of whose
// principal moments of inertia, is below mjMINVAL = 1e-15 ("mass and inertia of moving bodies
// must be larger than mjMINVAL"), and principal moments that break the triangle inequality
// A + B >= C; idmpc allows massless intermediate bodies and point masses. A mass under
// 1e-12 of the model's largest body mass, or a principal moment under 1e-12 of its largest
// principal moment (each bound at least 1e-13), is raised to that bound, at the body's centre
// of mass (its origin when massless) and about its principal axes. M(q) and h(q, v) then
// change by about 1e-12 relative, far below the 1e-9 the tests ask; the other bodies are
// written as they are. A triangle-inequality violation of rounding size (1e-9 relative) is
// closed; a larger one (a non-physical inertia) is an idmpc::Error.

#include <string>
#include <vector>

#include "idmpc/rbd/model.hpp"
#include "idmpc/rbd/robot_file.hpp"
#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

/// A contact shape at a frame of the model: a sphere centred at the frame's origin, or a box
/// with its half sizes along the frame's axes, centred at `offset` in the frame.
struct MjcfFoot {
  enum class Shape { Sphere, Box };
  std::string frame;  // a frame of the model on a moving body (model.frameIndex)
  Shape shape = Shape::Sphere;
  double radius = 0.0;                // Sphere: > 0
  Vec3 box_half_size = Vec3::Zero();  // Box: every entry > 0
  Vec3 offset = Vec3::Zero();         // the shape's centre in the frame, finite

  static MjcfFoot sphere(const std::string& frame, double radius) {
    return {frame, Shape::Sphere, radius, Vec3::Zero(), Vec3::Zero()};
  }
  static MjcfFoot box(const std::string& frame, const Vec3& half_size, const Vec3& offset = Vec3::Zero()) {
    return {frame, Shape::Box, 0.0, half_size, offset};
  }
};

struct MjcfOptions {
  std::vector<MjcfFoot> feet;
  bool floor = true;       // a plane at z = 0, normal +z
  double timestep = 5e-4;  // s, > 0
  double friction = 1.0;   // sliding friction of the feet and the floor, > 0 (MuJoCo takes
                           // the larger of the two); torsional 0.005, rolling 1e-4
  std::string model_name = "idmpc";
};

/// The MJCF text of `model` (see the top of this file). Throws idmpc::Error naming the element
/// and value for: an unknown foot frame, a foot on the world or twice the same frame, a foot
/// frame called "floor" with options.floor, a non-positive or non-finite size, timestep or
/// friction; an empty or repeated joint or body name (or a body called "world"); a free-flyer
/// that is not a child of the world or whose placement is not the identity; a negative or
/// non-finite mass or inertia, an inertia that is not positive semi-definite or breaks the
/// triangle inequality (beyond rounding).
std::string generateMjcf(const Model& model, const MjcfOptions& options = {});

/// The MuJoCo plant of a robot file (docs/robot_file.md): a sphere of the foot's radius at each
/// point foot, a 10 mm thick box of the sole's size above each surface foot's sole plane.
MjcfOptions mjcfOptionsFor(const RobotDescription& robot);

}  // namespace idmpc
