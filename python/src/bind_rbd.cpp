// Models, Data and the rigid-body algorithms with their derivatives: Pinocchio's shape,
// rnea(model, data, q, v, a), with fresh arrays returned and Data's fields as views.

#include <pybind11/stl.h>

#include <chrono>
#include <random>

#include "common.hpp"
#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"
#include "idmpc/rbd/minv.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"
#include "idmpc/rbd/reduced_model.hpp"
#include "idmpc/rbd/robot_file.hpp"
#include "idmpc/rbd/srdf.hpp"
#include "idmpc/rbd/urdf.hpp"

namespace idmpc::python {

namespace {

/// Data made for another model (or before bodies were added) would be read out of bounds.
void checkData(const Model& model, const Data& data, const char* function) {
  if (static_cast<int>(data.oMi.size()) != model.nbodies || data.tau.size() != model.nv ||
      data.oMf.size() != model.frames.size()) {
    fail(function, ": this Data was made for another model (", data.oMi.size(), " bodies, nv = ", data.tau.size(),
         "; the model has ", model.nbodies, " bodies, nv = ", model.nv, "): make it with Data(model)");
  }
}

/// A frame given by index or by name.
int frameArg(const Model& model, py::handle frame, const char* function) {
  if (py::isinstance<py::str>(frame)) return model.frameIndex(frame.cast<std::string>());
  if (!py::isinstance<py::int_>(frame)) {
    throw py::type_error(std::string(function) + ": argument 'frame' must be a frame index (int) or name (str)");
  }
  const long k = frame.cast<long>();
  if (k < 0 || k >= static_cast<long>(model.frames.size())) {
    fail(function, ": frame index ", k, " out of range (the model has ", model.frames.size(), " frames)");
  }
  return static_cast<int>(k);
}

/// External forces at frames: the list and the stacked vector f, or neither.
struct FrameForcesArg {
  std::vector<FrameForce> forces;
  VectorX f;
  bool given = false;

  FrameForcesArg(const Model& model, py::handle forces_in, py::handle f_in, const char* function) {
    if (forces_in.is_none() && f_in.is_none()) return;
    if (forces_in.is_none() || f_in.is_none()) fail(function, ": give both 'forces' and 'f', or neither");
    try {
      forces = forces_in.cast<std::vector<FrameForce>>();
    } catch (const py::cast_error&) {
      const auto type_name = [](py::handle h) { return py::type::handle_of(h).attr("__name__").cast<std::string>(); };
      if (py::isinstance<py::sequence>(forces_in) && !py::isinstance<py::str>(forces_in)) {
        const auto items = forces_in.cast<py::sequence>();
        for (size_t k = 0; k < items.size(); ++k) {
          if (!py::isinstance<FrameForce>(items[k])) {
            fail(function, ": 'forces'[", k, "] is a ", type_name(items[k]),
                 ", not a FrameForce (idmpc.FrameForce(model, frame, type))");
          }
        }
      }
      fail(function, ": 'forces' must be a list of FrameForce (idmpc.FrameForce(model, frame, type)), got a ",
           type_name(forces_in));
    }
    for (const FrameForce& c : forces) {
      if (c.frame < 0 || c.frame >= static_cast<int>(model.frames.size())) {
        fail(function, ": a force's frame index ", c.frame, " is out of range (", model.frames.size(), " frames)");
      }
    }
    f = VectorArg(f_in, function, "f", totalDim(forces)).copy();
    given = true;
  }
};

constexpr auto kForces = "forces";

/// One of the nv x nv Jacobians of integrate or difference (configuration.hpp) at (x0, x1): x0 a
/// configuration, x1 a velocity when its name is "v", else a configuration.
using TangentMapFn = void (*)(const Model&, ConstVecRef, ConstVecRef, Eigen::Ref<MatrixX>);
py::array tangentMap(TangentMapFn map, const Model& model, py::handle x0, py::handle x1, const char* function,
                     const char* name0, const char* name1) {
  const bool velocity = std::string(name1) == "v";
  const VectorArg a(x0, function, name0, model.nq), b(x1, function, name1, velocity ? model.nv : model.nq);
  MatrixX J(model.nv, model.nv);
  map(model, a, b, J);
  return toMatrix(J);
}


}  // namespace

void bindRbd(py::module_& m) {
  py::enum_<JointKind>(m, "JointKind", "The moving joint types.")
      .value("REVOLUTE", JointKind::Revolute)
      .value("PRISMATIC", JointKind::Prismatic)
      .value("FREE_FLYER", JointKind::FreeFlyer);
  py::enum_<FrameKind>(m, "FrameKind", "What a frame marks.")
      .value("BODY", FrameKind::Body)
      .value("JOINT", FrameKind::Joint)
      .value("FIXED", FrameKind::Fixed)
      .value("OPERATIONAL", FrameKind::Operational);
  py::enum_<ReferenceFrame>(m, "ReferenceFrame", "The axes a frame quantity is expressed in.")
      .value("LOCAL", ReferenceFrame::Local)
      .value("LOCAL_WORLD_ALIGNED", ReferenceFrame::LocalWorldAligned)
      .value("WORLD", ReferenceFrame::World);
  py::enum_<ContactType>(m, "ContactType", "A point force (3, world-aligned) or a surface wrench (6, frame axes).")
      .value("POINT", ContactType::Point)
      .value("SURFACE", ContactType::Surface);

  py::class_<JointModel>(m, "JointModel", "A moving joint: its kind, axis and indices in q and v.")
      .def_readonly("kind", &JointModel::kind, "The joint type.")
      .def_property_readonly("axis", [](const JointModel& j) { return toArray(j.axis); }, "The unit axis in the joint frame.")
      .def_readonly("idx_q", &JointModel::idx_q, "The first index in q.")
      .def_readonly("idx_v", &JointModel::idx_v, "The first index in v.")
      .def_readonly("nq", &JointModel::nq, "Its configuration size.")
      .def_readonly("nv", &JointModel::nv, "Its velocity size.");

  py::class_<Frame>(m, "Frame", "A named frame attached to a body.")
      .def(py::init([](std::string name, int body, const SE3& placement, FrameKind kind) {
             return Frame{std::move(name), body, placement, kind};
           }),
           py::arg("name"), py::arg("body"), py::arg("placement") = SE3(), py::arg("kind") = FrameKind::Operational,
           "A frame on `body` at `placement` in the body's frame.")
      .def_readwrite("name", &Frame::name, "The frame's name.")
      .def_readwrite("body", &Frame::body, "The body it is attached to (0: the world).")
      .def_readwrite("placement", &Frame::placement, "bMf, the frame in its body's frame.")
      .def_readwrite("kind", &Frame::kind, "What the frame marks.")
      .def("__repr__", [](const Frame& f) { return "Frame('" + f.name + "', body=" + std::to_string(f.body) + ")"; });

  py::class_<FrameForce>(m, "FrameForce", "An external force at a frame: its index and type.")
      .def(py::init([](const Model& model, py::handle frame, ContactType type) {
             return FrameForce{frameArg(model, frame, "FrameForce"), type};
           }),
           py::arg("model"), py::arg("frame"), py::arg("type") = ContactType::Point,
           "The force at `frame` (index or name) of `model`.")
      .def_readonly("frame", &FrameForce::frame, "The frame index.")
      .def_readonly("type", &FrameForce::type, "Point or surface.");

  py::class_<Model>(m, "Model", "A kinematic tree with inertias, limits and frames. Body 0 is the world.")
      .def(py::init<>(), "An empty model (the world only); add bodies with add_body.")
      .def("add_body",
           [](Model& model, int parent, JointKind kind, py::handle axis, const SE3& placement, const Inertia& inertia,
              const std::string& joint, const std::string& body) {
             return model.addBody(parent, kind, vec3Arg(axis, "Model.add_body", "axis"), placement, inertia, joint, body);
           },
           py::arg("parent"), py::arg("kind"), py::arg("axis"), py::arg("placement"), py::arg("inertia"),
           py::arg("joint_name"), py::arg("body_name"),
           "Appends a body moved by a joint placed at `placement` in the parent; returns the body index.")
      .def("add_frame", &Model::addFrame, py::arg("frame"), "Adds a frame; returns its index.")
      .def("set_passive", &Model::setPassive, py::arg("joint_name"), "Marks a joint passive (no actuator).")
      .def("set_limits", &Model::setLimits, py::arg("joint_name"), py::arg("lower"), py::arg("upper"),
           py::arg("velocity"), py::arg("effort"), "Sets a 1-dof joint's position range, speed and torque limits.")
      .def("set_soft_limits", &Model::setSoftLimits, py::arg("joint_name"), py::arg("soft_lower"), py::arg("soft_upper"),
           "Sets a 1-dof joint's soft position range, within its position range.")
      .def_readonly("nq", &Model::nq, "The configuration size.")
      .def_readonly("nv", &Model::nv, "The velocity (tangent) size.")
      .def_readonly("nbodies", &Model::nbodies, "The number of bodies, the world included.")
      .def_readonly("parents", &Model::parents, "The parent of each body (entry 0: the world).")
      .def_readonly("joints", &Model::joints, "The joint of each body (entry 0 unused).")
      .def_readonly("joint_placements", &Model::joint_placements, "parentMjoint of each body.")
      .def_readonly("inertias", &Model::inertias, "Each body's spatial inertia in its frame.")
      .def_readonly("joint_names", &Model::joint_names, "The joint names, per body.")
      .def_readonly("body_names", &Model::body_names, "The body names.")
      .def_readonly("frames", &Model::frames, "The frames.")
      .def_readonly("passive_dofs", &Model::passive_dofs, "The v indices without an actuator.")
      .def_readonly("actuated_dofs", &Model::actuated_dofs, "The v indices with one.")
      .def_property_readonly("lower_position_limit", [](const Model& mo) { return toArray(mo.lower_position_limit); }, "Per q index.")
      .def_property_readonly("upper_position_limit", [](const Model& mo) { return toArray(mo.upper_position_limit); }, "Per q index.")
      .def_property_readonly("velocity_limit", [](const Model& mo) { return toArray(mo.velocity_limit); }, "Per v index.")
      .def_property_readonly("effort_limit", [](const Model& mo) { return toArray(mo.effort_limit); }, "Per v index.")
      .def_property("gravity", [](const Model& mo) { return toArray(mo.gravity); },
                    [](Model& mo, py::handle g) {
                      const Vec3 gravity = vec3Arg(g, "Model.gravity", "value");
                      if (!gravity.allFinite()) fail("Model.gravity: must be finite, got (", gravity.transpose(), ")");
                      mo.gravity = gravity;
                    },
                    "The gravity vector (world, m/s^2).")
      .def_property_readonly("npassive", &Model::npassive, "The number of passive dofs.")
      .def_property_readonly("nactuated", &Model::nactuated, "The number of actuated dofs.")
      .def("has_free_flyer_root", &Model::hasFreeFlyerRoot, "Whether body 1 is a free-flyer on the world.")
      .def("total_mass", &Model::totalMass, "The sum of the bodies' masses (kg).")
      .def("has_frame", &Model::hasFrame, py::arg("name"), "Whether a frame has this name.")
      .def("frame_index",
           [](const Model& mo, const std::string& name, py::object kind) {
             return kind.is_none() ? mo.frameIndex(name) : mo.frameIndex(name, kind.cast<FrameKind>());
           },
           py::arg("name"), py::arg("kind") = py::none(),
           "The index of a frame; with `kind`, of that kind. A name shared by frames that do not coincide is "
           "ambiguous (idmpc.Error naming them): choose with `kind` or 'name@kind'.")
      .def_readonly("load_warnings", &Model::load_warnings, "What the loader found odd but usable.")
      .def("has_joint", &Model::hasJoint, py::arg("name"), "Whether a joint has this name.")
      .def("joint_index", &Model::jointIndex, py::arg("name"), "The body index of a joint (idmpc.Error if none).")
      .def("describe", &Model::describe, "A readable description of the tree, limits and frames.")
      .def("__repr__", [](const Model& mo) {
        return "Model(nq=" + std::to_string(mo.nq) + ", nv=" + std::to_string(mo.nv) + ", bodies=" +
               std::to_string(mo.nbodies) + ", frames=" + std::to_string(mo.frames.size()) + ")";
      });

  py::class_<Data>(m, "Data",
                   "The workspace of the algorithms for one model. The array fields are views into it: the next "
                   "algorithm overwrites them (copy what you keep).")
      .def(py::init<const Model&>(), py::arg("model"), "A workspace sized for `model`.")
      .def_property_readonly("tau", [](py::object s) { return vectorView(s.cast<Data&>().tau, s); }, "rnea's output (nv).")
      .def_property_readonly("ddq", [](py::object s) { return vectorView(s.cast<Data&>().ddq, s); }, "aba's output (nv).")
      .def_property_readonly("nle", [](py::object s) { return vectorView(s.cast<Data&>().nle, s); }, "C(q, v) v + g(q) (nv).")
      .def_property_readonly("g", [](py::object s) { return vectorView(s.cast<Data&>().g, s); }, "g(q) (nv).")
      .def_property_readonly("M", [](py::object s) { return matrixView(s.cast<Data&>().M, s); }, "The joint-space inertia.")
      .def_property_readonly("Minv", [](py::object s) { return matrixView(s.cast<Data&>().Minv, s); }, "Its inverse.")
      .def_property_readonly("J", [](py::object s) { return matrixView(s.cast<Data&>().J, s); }, "The world joint Jacobian (6 x nv).")
      .def_property_readonly("dtau_dq", [](py::object s) { return matrixView(s.cast<Data&>().dtau_dq, s); }, "d rnea / d q.")
      .def_property_readonly("dtau_dv", [](py::object s) { return matrixView(s.cast<Data&>().dtau_dv, s); }, "d rnea / d v.")
      .def_property_readonly("ddq_dq", [](py::object s) { return matrixView(s.cast<Data&>().ddq_dq, s); }, "d aba / d q.")
      .def_property_readonly("ddq_dv", [](py::object s) { return matrixView(s.cast<Data&>().ddq_dv, s); }, "d aba / d v.")
      .def_readonly("oMi", &Data::oMi, "The body placements in the world (copies).")
      .def_readonly("oMf", &Data::oMf, "The frame placements (update_frame_placements; copies).")
      .def_readonly("liMi", &Data::liMi, "Each body in its parent (copies).")
      .def_readonly("v", &Data::v, "The body velocities, local (copies).")
      .def_readonly("a", &Data::a, "The body accelerations without gravity, local (copies).");

  // Models.
  m.def("build_chain", &buildChain, py::arg("n"), py::arg("n_passive") = 0,
        "The paper's planar chain of n links (1 m, 1 kg), the last n_passive joints passive; angles from the upward vertical.");
  m.def("model_directory", &modelDirectory, "The directory of idmpc's model files.");
  m.def("load_model", &loadModel, py::arg("spec"), py::arg("strict") = false,
        "A model by name: 'chain:N', 'chain:N:P', 'arm', 'anymal', 'odd', or a URDF path (append '@floating' for a free-flyer).");
  auto urdfOptions = [](bool floating, std::vector<std::string> passive, bool strict, const std::string& mimic) {
    UrdfOptions o;
    o.root = floating ? RootJoint::FreeFlyer : RootJoint::Fixed;
    o.passive_joints = std::move(passive);
    o.strict = strict;
    if (mimic != "lock" && mimic != "independent") {
      fail("load_urdf: mimic must be 'lock' or 'independent', got '", mimic, "'");
    }
    o.mimic = mimic == "lock" ? MimicJoints::Lock : MimicJoints::Independent;
    return o;
  };
  m.def("load_urdf",
        [urdfOptions](const std::string& path, bool floating, std::vector<std::string> passive, bool strict,
                      const std::string& mimic) {
          return loadUrdf(path, urdfOptions(floating, std::move(passive), strict, mimic));
        },
        py::arg("path"), py::arg("floating") = false, py::arg("passive_joints") = std::vector<std::string>{},
        py::arg("strict") = false, py::arg("mimic") = "lock",
        "A model from a URDF file, with a free-flyer root when `floating`; fixed joints become frames. "
        "Warnings are in model.load_warnings (errors when `strict`); mimic joints are locked ('lock') or "
        "kept ('independent').");
  m.def("load_urdf_from_string",
        [urdfOptions](const std::string& xml, bool floating, std::vector<std::string> passive, bool strict,
                      const std::string& mimic) {
          return loadUrdfFromString(xml, urdfOptions(floating, std::move(passive), strict, mimic));
        },
        py::arg("xml"), py::arg("floating") = false, py::arg("passive_joints") = std::vector<std::string>{},
        py::arg("strict") = false, py::arg("mimic") = "lock", "The same from the text of a URDF.");
  m.def("lock_joints",
        [](const Model& mo, const std::vector<std::string>& names, py::handle q) {
          const VectorArg qa(q, "lock_joints", "q_reference", mo.nq);
          return lockJoints(mo, names, qa.ref());
        },
        py::arg("model"), py::arg("joints"), py::arg("q_reference"),
        "The model with the named joints locked at their values in q_reference (Pinocchio's buildReducedModel).");

  py::enum_<FootKind>(m, "FootKind", "A point foot (a sphere) or a surface foot (a rectangular sole).")
      .value("POINT", FootKind::Point)
      .value("SURFACE", FootKind::Surface);
  py::class_<RobotFoot>(m, "RobotFoot", "A foot of a robot file.")
      .def_readonly("name", &RobotFoot::name, "The contact frame.")
      .def_readonly("kind", &RobotFoot::kind, "POINT or SURFACE.")
      .def_readonly("radius", &RobotFoot::radius, "A point foot's sphere radius (m).")
      .def_readonly("sole_length", &RobotFoot::sole_length, "A surface foot's sole, along the frame's x (m).")
      .def_readonly("sole_width", &RobotFoot::sole_width, "... along its y (m).");
  py::class_<RobotDescription>(m, "RobotDescription", "A robot as its robot file describes it.")
      .def_readonly("name", &RobotDescription::name, "The robot's name.")
      .def_readonly("path", &RobotDescription::path, "The robot file.")
      .def_readonly("urdf_path", &RobotDescription::urdf_path, "The URDF it names, resolved.")
      .def_readonly("srdf_path", &RobotDescription::srdf_path, "The SRDF it names, resolved ('' when none).")
      .def_readonly("model", &RobotDescription::model, "The model (a copy).")
      .def_property_readonly("q_standing", [](const RobotDescription& r) { return toArray(r.q_standing); },
                             "The standing configuration, the lowest foot on the ground.")
      .def_readonly("standing_height", &RobotDescription::standing_height, "The root body's height when standing (m).")
      .def_readonly("feet", &RobotDescription::feet, "The feet (RobotFoot), in file order.")
      .def_readonly("locked_joints", &RobotDescription::locked_joints, "The joints locked at the standing q.")
      .def_readonly("srdf_states", &RobotDescription::srdf_states, "The SRDF's group states.")
      .def("describe", &RobotDescription::describe, "The files, feet, standing height and the model, as text.");
  m.def("load_robot_file", &loadRobotFile, py::arg("path"), py::arg("strict") = false,
        "A robot from its YAML robot file (docs/robot_file.md).");

  // SRDF: the group states and the disabled collision pairs (docs/conventions.md, "SRDF").
  py::class_<SrdfGroupState>(m, "SrdfGroupState", "A named configuration of a group (SRDF <group_state>).")
      .def_readonly("name", &SrdfGroupState::name, "The state's name.")
      .def_readonly("group", &SrdfGroupState::group, "The group it sets.")
      .def_readonly("joint_values", &SrdfGroupState::joint_values,
                    "The values of each joint, a dict by joint name (seven for a free-flyer: x y z qx qy qz qw).")
      .def("__repr__", [](const SrdfGroupState& s) {
        return "SrdfGroupState('" + s.name + "', group='" + s.group + "', joints=" +
               std::to_string(s.joint_values.size()) + ")";
      });
  py::class_<Srdf>(m, "Srdf", "What idmpc reads of an SRDF: the robot's name, the group states and the disabled collision pairs.")
      .def_readonly("source", &Srdf::source, "The path it was read from, or the source given with the text.")
      .def_readonly("robot", &Srdf::robot, "The robot's name ('' if the file gives none).")
      .def_readonly("group_states", &Srdf::group_states, "The group states in file order (copies).")
      .def_property_readonly(
          "disabled_collisions",
          [](const Srdf& s) {
            py::list pairs;
            for (const SrdfDisabledCollision& p : s.disabled_collisions) pairs.append(py::make_tuple(p.link1, p.link2, p.reason));
            return pairs;
          },
          "The disabled collision pairs in file order, as (link1, link2, reason) tuples (reason '' if none given).")
      .def("has_group_state", &Srdf::hasGroupState, py::arg("name"), "Whether the SRDF has a group state of this name.")
      .def("group_state", &Srdf::groupState, py::arg("name"),
           "The group state of this name (a copy; idmpc.Error listing the states if none).")
      .def("__repr__", [](const Srdf& s) {
        return "Srdf('" + s.robot + "', states=" + std::to_string(s.group_states.size()) +
               ", disabled_collisions=" + std::to_string(s.disabled_collisions.size()) + ")";
      });
  m.def("read_srdf", &readSrdf, py::arg("path"),
        "An SRDF file's group states and disabled collision pairs (idmpc.Error naming the element and value).");
  m.def("read_srdf_from_string", &readSrdfFromString, py::arg("xml"), py::arg("source") = "<string>",
        "The same from the text of an SRDF; `source` names it in messages.");
  m.def("group_state_configuration",
        [](const Model& mo, const Srdf& srdf, const std::string& name, bool return_skipped) -> py::object {
          std::vector<std::string> skipped;
          py::array_t<double> q = toArray(groupStateConfiguration(mo, srdf, name, &skipped));
          if (return_skipped) return py::make_tuple(q, skipped);
          return q;
        },
        py::arg("model"), py::arg("srdf"), py::arg("name"), py::arg("return_skipped") = false,
        "The configuration q (nq) of a group state: the neutral configuration with the state's values written in. "
        "Joints the model lacks are skipped ((q, skipped names) when `return_skipped`); 'root_joint' names the "
        "model's free-flyer; a value outside its joint's range is an idmpc.Error.");

  // Dynamics. Each returns a fresh array; Data keeps the same values in its fields.
  m.def("rnea",
        [](const Model& mo, Data& d, py::handle q, py::handle v, py::handle a, py::handle forces, py::handle f) {
          checkData(mo, d, "rnea");
          const VectorArg qa(q, "rnea", "q", mo.nq), va(v, "rnea", "v", mo.nv), aa(a, "rnea", "a", mo.nv);
          if (forces.is_none() && f.is_none()) return toArray(rnea(mo, d, qa, va, aa));
          const FrameForcesArg ff(mo, forces, f, "rnea");
          return toArray(rnea(mo, d, qa, va, aa, ff.forces, ff.f));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"), py::arg(kForces) = py::none(),
        py::arg("f") = py::none(),
        "Inverse dynamics tau = M a + C v + g - sum J_k^T f_k (RNEA), with optional frame forces.");
  m.def("_rnea_loop",
        [](const Model& mo, Data& d, py::handle q, py::handle v, py::handle a, int n) {
          checkData(mo, d, "_rnea_loop");
          const VectorArg qa(q, "_rnea_loop", "q", mo.nq), va(v, "_rnea_loop", "v", mo.nv), aa(a, "_rnea_loop", "a", mo.nv);
          if (n < 1) fail("_rnea_loop: n must be >= 1, got ", n);
          const auto start = std::chrono::steady_clock::now();
          for (int k = 0; k < n; ++k) rnea(mo, d, qa, va, aa);
          return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / n;
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"), py::arg("n"),
        "The seconds of one C++ rnea call, the mean of n calls in a C++ loop: the reference of "
        "bench/python/rnea_overhead.py.");
  m.def("aba",
        [](const Model& mo, Data& d, py::handle q, py::handle v, py::handle tau, py::handle forces, py::handle f) {
          checkData(mo, d, "aba");
          const VectorArg qa(q, "aba", "q", mo.nq), va(v, "aba", "v", mo.nv), ta(tau, "aba", "tau", mo.nv);
          if (forces.is_none() && f.is_none()) return toArray(aba(mo, d, qa, va, ta));
          const FrameForcesArg ff(mo, forces, f, "aba");
          return toArray(aba(mo, d, qa, va, ta, ff.forces, ff.f));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("tau"), py::arg(kForces) = py::none(),
        py::arg("f") = py::none(), "Forward dynamics ddq = M^-1 (tau - C v - g + sum J_k^T f_k) (ABA).");
  m.def("crba",
        [](const Model& mo, Data& d, py::handle q) {
          checkData(mo, d, "crba");
          return toMatrix(crba(mo, d, VectorArg(q, "crba", "q", mo.nq)));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), "The joint-space inertia M(q) (CRBA), both triangles.");
  m.def("compute_minverse",
        [](const Model& mo, Data& d, py::handle q) {
          checkData(mo, d, "compute_minverse");
          return toMatrix(computeMinverse(mo, d, VectorArg(q, "compute_minverse", "q", mo.nq)));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), "M(q)^-1 without forming M.");
  m.def("minv_times",
        [](const Model& mo, Data& d, py::handle q, py::handle w) {
          checkData(mo, d, "minv_times");
          return toArray(minvTimes(mo, d, VectorArg(q, "minv_times", "q", mo.nq), VectorArg(w, "minv_times", "w", mo.nv)));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("w"), "M(q)^-1 w in O(n).");
  m.def("non_linear_effects",
        [](const Model& mo, Data& d, py::handle q, py::handle v) {
          checkData(mo, d, "non_linear_effects");
          return toArray(nonLinearEffects(mo, d, VectorArg(q, "non_linear_effects", "q", mo.nq),
                                          VectorArg(v, "non_linear_effects", "v", mo.nv)));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), "C(q, v) v + g(q).");
  m.def("compute_gravity",
        [](const Model& mo, Data& d, py::handle q) {
          checkData(mo, d, "compute_gravity");
          return toArray(computeGravity(mo, d, VectorArg(q, "compute_gravity", "q", mo.nq)));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), "g(q).");

  // Derivatives (tangent coordinates in q).
  m.def("compute_rnea_derivatives",
        [](const Model& mo, Data& d, py::handle q, py::handle v, py::handle a, py::handle forces, py::handle f) {
          const char* fn = "compute_rnea_derivatives";
          checkData(mo, d, fn);
          const VectorArg qa(q, fn, "q", mo.nq), va(v, fn, "v", mo.nv), aa(a, fn, "a", mo.nv);
          if (forces.is_none() && f.is_none()) {
            computeRneaDerivatives(mo, d, qa, va, aa);
            return py::make_tuple(toMatrix(d.dtau_dq), toMatrix(d.dtau_dv), toMatrix(d.M));
          }
          const FrameForcesArg ff(mo, forces, f, fn);
          MatrixX dtau_df(mo.nv, ff.f.size());
          computeRneaDerivatives(mo, d, qa, va, aa, ff.forces, ff.f, dtau_df);
          return py::make_tuple(toMatrix(d.dtau_dq), toMatrix(d.dtau_dv), toMatrix(d.M), toMatrix(dtau_df));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"), py::arg(kForces) = py::none(),
        py::arg("f") = py::none(),
        "(d tau/d q, d tau/d v, M), and d tau/d f with frame forces: the analytical derivatives of RNEA.");
  m.def("compute_aba_derivatives",
        [](const Model& mo, Data& d, py::handle q, py::handle v, py::handle tau, py::handle forces, py::handle f) {
          const char* fn = "compute_aba_derivatives";
          checkData(mo, d, fn);
          const VectorArg qa(q, fn, "q", mo.nq), va(v, fn, "v", mo.nv), ta(tau, fn, "tau", mo.nv);
          if (forces.is_none() && f.is_none()) {
            computeAbaDerivatives(mo, d, qa, va, ta);
            return py::make_tuple(toMatrix(d.ddq_dq), toMatrix(d.ddq_dv), toMatrix(d.Minv));
          }
          const FrameForcesArg ff(mo, forces, f, fn);
          MatrixX ddq_df(mo.nv, ff.f.size());
          computeAbaDerivatives(mo, d, qa, va, ta, ff.forces, ff.f, ddq_df);
          return py::make_tuple(toMatrix(d.ddq_dq), toMatrix(d.ddq_dv), toMatrix(d.Minv), toMatrix(ddq_df));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("tau"), py::arg(kForces) = py::none(),
        py::arg("f") = py::none(),
        "(d ddq/d q, d ddq/d v, M^-1 = d ddq/d tau), and d ddq/d f with frame forces: the derivatives of ABA.");
  m.def("rnea_vjp",
        [](const Model& mo, Data& d, py::handle q, py::handle v, py::handle a, py::handle w) {
          const char* fn = "rnea_vjp";
          checkData(mo, d, fn);
          const VectorArg qa(q, fn, "q", mo.nq), va(v, fn, "v", mo.nv), aa(a, fn, "a", mo.nv), wa(w, fn, "w", mo.nv);
          rnea(mo, d, qa, va, aa);
          VectorX wdq(mo.nv), wdv(mo.nv), wda(mo.nv);
          rneaVjp(mo, d, va, aa, wa, wdq, wdv, wda);
          return py::make_tuple(toArray(wdq), toArray(wdv), toArray(wda));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"), py::arg("w"),
        "(w^T d tau/d q, w^T d tau/d v, w^T M) in O(n), after an RNEA pass at (q, v, a).");

  // Configurations.
  m.def("integrate",
        [](const Model& mo, py::handle q, py::handle v) {
          return toArray(integrate(mo, VectorArg(q, "integrate", "q", mo.nq), VectorArg(v, "integrate", "v", mo.nv)));
        },
        py::arg("model"), py::arg("q"), py::arg("v"), "q (+) v: the configuration reached by the velocity v in unit time.");
  m.def("difference",
        [](const Model& mo, py::handle q0, py::handle q1) {
          return toArray(difference(mo, VectorArg(q0, "difference", "q0", mo.nq), VectorArg(q1, "difference", "q1", mo.nq)));
        },
        py::arg("model"), py::arg("q0"), py::arg("q1"), "q1 (-) q0: the velocity v with q0 (+) v = q1.");
  m.def("neutral_configuration", [](const Model& mo) { return toArray(neutralConfiguration(mo)); }, py::arg("model"),
        "Zeros, with identity quaternions.");
  m.def("random_configuration",
        [](const Model& mo, unsigned seed) {
          std::mt19937 rng(seed);
          return toArray(randomConfiguration(mo, rng));
        },
        py::arg("model"), py::arg("seed") = 0u, "A random configuration within the joint limits (reproducible by seed).");
  m.def("normalize_configuration",
        [](const Model& mo, py::handle q) {
          VectorX out = VectorArg(q, "normalize_configuration", "q", mo.nq).copy();
          normalizeConfiguration(mo, out);
          return toArray(out);
        },
        py::arg("model"), py::arg("q"), "q with its quaternions normalised (a new array).");
  m.def("d_integrate_dq",
        [](const Model& mo, py::handle q, py::handle v) { return tangentMap(&dIntegrateDq, mo, q, v, "d_integrate_dq", "q", "v"); },
        py::arg("model"), py::arg("q"), py::arg("v"), "d (q (+) v) / d q in tangent coordinates (nv x nv).");
  m.def("d_integrate_dv",
        [](const Model& mo, py::handle q, py::handle v) { return tangentMap(&dIntegrateDv, mo, q, v, "d_integrate_dv", "q", "v"); },
        py::arg("model"), py::arg("q"), py::arg("v"), "d (q (+) v) / d v (nv x nv).");
  m.def("d_difference_dq0",
        [](const Model& mo, py::handle q0, py::handle q1) {
          return tangentMap(&dDifferenceDq0, mo, q0, q1, "d_difference_dq0", "q0", "q1");
        },
        py::arg("model"), py::arg("q0"), py::arg("q1"), "d (q1 (-) q0) / d q0 (nv x nv).");
  m.def("d_difference_dq1",
        [](const Model& mo, py::handle q0, py::handle q1) {
          return tangentMap(&dDifferenceDq1, mo, q0, q1, "d_difference_dq1", "q0", "q1");
        },
        py::arg("model"), py::arg("q0"), py::arg("q1"), "d (q1 (-) q0) / d q1 (nv x nv).");

  // Kinematics and frames.
  m.def("forward_kinematics",
        [](const Model& mo, Data& d, py::handle q, py::handle v, py::handle a) {
          const char* fn = "forward_kinematics";
          checkData(mo, d, fn);
          const VectorArg qa(q, fn, "q", mo.nq);
          if (v.is_none()) {
            if (!a.is_none()) fail(fn, ": 'a' needs 'v'");
            forwardKinematics(mo, d, qa);
          } else if (a.is_none()) {
            forwardKinematics(mo, d, qa, VectorArg(v, fn, "v", mo.nv));
          } else {
            forwardKinematics(mo, d, qa, VectorArg(v, fn, "v", mo.nv), VectorArg(a, fn, "a", mo.nv));
          }
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v") = py::none(), py::arg("a") = py::none(),
        "The body placements (and velocities, accelerations when v, a are given) into data.");
  m.def("update_frame_placements",
        [](const Model& mo, Data& d) {
          checkData(mo, d, "update_frame_placements");
          updateFramePlacements(mo, d);
        },
        py::arg("model"), py::arg("data"), "data.oMf from data.oMi (after forward_kinematics).");
  m.def("frame_placement",
        [](const Model& mo, const Data& d, py::handle frame) {
          checkData(mo, d, "frame_placement");
          return framePlacement(mo, d, frameArg(mo, frame, "frame_placement"));
        },
        py::arg("model"), py::arg("data"), py::arg("frame"), "The world placement of a frame (index or name).");
  m.def("frame_velocity",
        [](const Model& mo, const Data& d, py::handle frame, ReferenceFrame rf) {
          checkData(mo, d, "frame_velocity");
          return frameVelocity(mo, d, frameArg(mo, frame, "frame_velocity"), rf);
        },
        py::arg("model"), py::arg("data"), py::arg("frame"), py::arg("rf") = ReferenceFrame::Local,
        "The spatial velocity of a frame in the axes of rf.");
  m.def("frame_acceleration",
        [](const Model& mo, const Data& d, py::handle frame, ReferenceFrame rf) {
          checkData(mo, d, "frame_acceleration");
          return frameAcceleration(mo, d, frameArg(mo, frame, "frame_acceleration"), rf);
        },
        py::arg("model"), py::arg("data"), py::arg("frame"), py::arg("rf") = ReferenceFrame::Local,
        "The spatial acceleration of a frame in the axes of rf.");
  m.def("frame_classical_acceleration",
        [](const Model& mo, const Data& d, py::handle frame, ReferenceFrame rf) {
          checkData(mo, d, "frame_classical_acceleration");
          return frameClassicalAcceleration(mo, d, frameArg(mo, frame, "frame_classical_acceleration"), rf);
        },
        py::arg("model"), py::arg("data"), py::arg("frame"), py::arg("rf") = ReferenceFrame::LocalWorldAligned,
        "The classical acceleration of the frame origin and the angular acceleration.");
  m.def("compute_joint_jacobians",
        [](const Model& mo, Data& d, py::handle q) {
          checkData(mo, d, "compute_joint_jacobians");
          computeJointJacobians(mo, d, VectorArg(q, "compute_joint_jacobians", "q", mo.nq));
          return toMatrix(d.J);
        },
        py::arg("model"), py::arg("data"), py::arg("q"), "The world joint Jacobian (6 x nv), also in data.J.");
  m.def("get_frame_jacobian",
        [](const Model& mo, const Data& d, py::handle frame, ReferenceFrame rf) {
          checkData(mo, d, "get_frame_jacobian");
          Matrix6X J(6, mo.nv);
          getFrameJacobian(mo, d, frameArg(mo, frame, "get_frame_jacobian"), rf, J);
          return toMatrix(J);
        },
        py::arg("model"), py::arg("data"), py::arg("frame"), py::arg("rf") = ReferenceFrame::Local,
        "A frame's 6 x nv Jacobian from data.J (after compute_joint_jacobians).");
  m.def("compute_frame_jacobian",
        [](const Model& mo, Data& d, py::handle q, py::handle frame, ReferenceFrame rf) {
          checkData(mo, d, "compute_frame_jacobian");
          Matrix6X J(6, mo.nv);
          computeFrameJacobian(mo, d, VectorArg(q, "compute_frame_jacobian", "q", mo.nq),
                               frameArg(mo, frame, "compute_frame_jacobian"), rf, J);
          return toMatrix(J);
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"), py::arg("rf") = ReferenceFrame::Local,
        "compute_joint_jacobians, then the frame's Jacobian (6 x nv).");
  m.def("compute_kinematics_world",
        [](const Model& mo, Data& d, py::handle q, py::handle v, py::handle a) {
          const char* fn = "compute_kinematics_world";
          checkData(mo, d, fn);
          computeKinematicsWorld(mo, d, VectorArg(q, fn, "q", mo.nq), VectorArg(v, fn, "v", mo.nv), VectorArg(a, fn, "a", mo.nv));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"),
        "The world pass that the frame derivatives read.");
  m.def("frame_point_position",
        [](const Model& mo, const Data& d, py::handle frame) {
          checkData(mo, d, "frame_point_position");
          return toArray(framePointPosition(mo, d, frameArg(mo, frame, "frame_point_position")));
        },
        py::arg("model"), py::arg("data"), py::arg("frame"), "A frame origin's world position (after a world pass).");
  m.def("frame_point_velocity",
        [](const Model& mo, const Data& d, py::handle frame) {
          checkData(mo, d, "frame_point_velocity");
          return toArray(framePointVelocity(mo, d, frameArg(mo, frame, "frame_point_velocity")));
        },
        py::arg("model"), py::arg("data"), py::arg("frame"), "A frame origin's world velocity (after a world pass).");
  m.def("frame_point_acceleration",
        [](const Model& mo, const Data& d, py::handle frame) {
          checkData(mo, d, "frame_point_acceleration");
          return toArray(framePointAcceleration(mo, d, frameArg(mo, frame, "frame_point_acceleration")));
        },
        py::arg("model"), py::arg("data"), py::arg("frame"),
        "A frame origin's classical acceleration, world axes (after a world pass).");
  m.def("frame_point_derivatives",
        [](const Model& mo, const Data& d, py::handle frame) {
          checkData(mo, d, "frame_point_derivatives");
          Matrix3X dp(3, mo.nv), dpdot(3, mo.nv), dpddot_dq(3, mo.nv), dpddot_dv(3, mo.nv);
          framePointDerivatives(mo, d, frameArg(mo, frame, "frame_point_derivatives"), dp, dpdot, dpddot_dq, dpddot_dv);
          return py::make_tuple(toMatrix(dp), toMatrix(dpdot), toMatrix(dpddot_dq), toMatrix(dpddot_dv));
        },
        py::arg("model"), py::arg("data"), py::arg("frame"),
        "(dp/dq, dpdot/dq, dpddot/dq, dpddot/dv), each 3 x nv, of a point frame (after a world pass).");
  m.def("frame_surface_velocity",
        [](const Model& mo, const Data& d, py::handle frame) {
          checkData(mo, d, "frame_surface_velocity");
          return frameSurfaceVelocity(mo, d, frameArg(mo, frame, "frame_surface_velocity"));
        },
        py::arg("model"), py::arg("data"), py::arg("frame"), "A frame's spatial velocity in its own axes (after a world pass).");
  m.def("frame_surface_acceleration",
        [](const Model& mo, const Data& d, py::handle frame) {
          checkData(mo, d, "frame_surface_acceleration");
          return frameSurfaceAcceleration(mo, d, frameArg(mo, frame, "frame_surface_acceleration"));
        },
        py::arg("model"), py::arg("data"), py::arg("frame"), "A frame's spatial acceleration in its own axes (after a world pass).");
  m.def("frame_surface_derivatives",
        [](const Model& mo, const Data& d, py::handle frame) {
          checkData(mo, d, "frame_surface_derivatives");
          Matrix6X dV_dq(6, mo.nv), dV_dv(6, mo.nv), dA_dq(6, mo.nv), dA_dv(6, mo.nv);
          frameSurfaceDerivatives(mo, d, frameArg(mo, frame, "frame_surface_derivatives"), dV_dq, dV_dv, dA_dq, dA_dv);
          return py::make_tuple(toMatrix(dV_dq), toMatrix(dV_dv), toMatrix(dA_dq), toMatrix(dA_dv));
        },
        py::arg("model"), py::arg("data"), py::arg("frame"),
        "(dV/dq, dV/dv, dA/dq, dA/dv), each 6 x nv, of a frame's local velocity V and acceleration A.");
}

}  // namespace idmpc::python
