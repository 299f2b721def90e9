// The plants: idmpc's own rigid-body simulator and MuJoCo.

#include <pybind11/stl.h>

#include "common.hpp"
#include "idmpc/sim/rigid_body_sim.hpp"
#ifdef IDMPC_HAVE_MUJOCO
#include "idmpc/sim/mujoco_sim.hpp"
#endif

namespace idmpc::python {

namespace {

/// The methods every plant shares, on the concrete class (for its own argument names).
template <class Sim, class Class>
void plantMethods(Class& c) {
  c.def("add_external_wrench", &Sim::addExternalWrench, py::arg("wrench"), "Adds a push (see ExternalWrench).")
      .def("clear_external_wrenches", &Sim::clearExternalWrenches, "Removes every push.")
      .def("scale_body_mass", &Sim::scaleBodyMass, py::arg("body"), py::arg("scale"),
           "Multiplies a body's mass and rotational inertia (centre of mass kept).")
      .def("add_payload",
           [](Sim& s, const std::string& body, double mass, py::handle p) {
             s.addPayload(body, mass, vec3Arg(p, "add_payload", "position"));
           },
           py::arg("body"), py::arg("mass"), py::arg("position"), "Adds a point mass at `position` in the body's frame.")
      .def("body_mass", &Sim::bodyMass, py::arg("body"), "A body's mass (kg).");
}

}  // namespace

void bindSim(py::module_& m) {
  py::class_<ExternalWrench>(m, "ExternalWrench", "A wrench on a body (world axes, at its centre of mass) over [t_begin, t_end).")
      .def(py::init([](std::string body, py::handle force, py::handle torque, double t_begin, double t_end) {
             ExternalWrench w;
             w.body = std::move(body);
             if (!force.is_none()) w.force = vec3Arg(force, "ExternalWrench", "force");
             if (!torque.is_none()) w.torque = vec3Arg(torque, "ExternalWrench", "torque");
             w.t_begin = t_begin;
             w.t_end = t_end;
             return w;
           }),
           py::arg("body"), py::arg("force") = py::none(), py::arg("torque") = py::none(), py::arg("t_begin") = 0.0,
           py::arg("t_end") = 0.0, "A push of `force` (N) and `torque` (N m) on `body`.")
      .def_readwrite("body", &ExternalWrench::body, "The body's name.")
      .def_property("force", [](const ExternalWrench& w) { return toArray(w.force); },
                    [](ExternalWrench& w, py::handle f) { w.force = vec3Arg(f, "ExternalWrench.force", "value"); }, "N.")
      .def_property("torque", [](const ExternalWrench& w) { return toArray(w.torque); },
                    [](ExternalWrench& w, py::handle f) { w.torque = vec3Arg(f, "ExternalWrench.torque", "value"); }, "N m.")
      .def_readwrite("t_begin", &ExternalWrench::t_begin, "Start, s.")
      .def_readwrite("t_end", &ExternalWrench::t_end, "End, s (exclusive).");

  py::class_<Plant>(m, "Plant", "A simulated robot: torque in, state out (passive entries of tau ignored).")
      .def("reset", [](Plant& p, py::handle q, py::handle v) { p.reset(vec(q, "reset", "q"), vec(v, "reset", "v")); },
           py::arg("q"), py::arg("v"), "Sets the state and zeroes the time.")
      .def("step",
           [](Plant& p, py::handle tau, double dt) {
             const VectorX t = vec(tau, "step", "tau");
             py::gil_scoped_release release;
             p.step(t, dt);
           },
           py::arg("tau"), py::arg("dt"), "Advances by dt under tau (zero-order hold).")
      .def_property_readonly("q", [](const Plant& p) { return toArray(p.q()); }, "The configuration (a copy).")
      .def_property_readonly("v", [](const Plant& p) { return toArray(p.v()); }, "The velocity (a copy).")
      .def_property_readonly("time", &Plant::time, "The simulated time, s.")
      .def_property_readonly("failure", &Plant::failure, "Empty while the simulation is trustworthy.")
      .def("set_effort_limit",
           [](Plant& p, py::handle limit) { p.setEffortLimit(vec(limit, "set_effort_limit", "limit")); },
           py::arg("limit"), "Saturates every later step's torque at +-limit (nv entries; model.effort_limit).")
      .def_property_readonly("applied_torque", [](const Plant& p) { return toArray(p.appliedTorque()); },
                             "The torque the last step applied, after saturation (empty before a step).");

  py::class_<RigidBodySim, Plant> rbs(m, "RigidBodySim", "ABA with RK4 sub-steps, for fixed-base models (no contacts).");
  rbs.def(py::init<const Model&, double>(), py::arg("model"), py::arg("max_substep"),
          "A plant with its own copy of `model`, sub-steps of at most max_substep.")
      .def_property_readonly("model", &RigidBodySim::model, "The plant's model (with the perturbations).");
  plantMethods<RigidBodySim>(rbs);

#ifdef IDMPC_HAVE_MUJOCO
  py::class_<MujocoSim, Plant> mjs(m, "MujocoSim", "MuJoCo as the plant, loaded from an MJCF with the model's joint names.");
  mjs.def(py::init<const Model&, const std::string&, double>(), py::arg("model"), py::arg("mjcf_path"),
          py::arg("timestep") = 0.0, py::keep_alive<1, 2>(), "A MuJoCo plant (timestep > 0 overrides the MJCF's).")
      .def_property_readonly("timestep", &MujocoSim::timestep, "MuJoCo's step, s.")
      .def("position", [](const MujocoSim& s, const std::string& name) { return toArray(s.position(name)); },
           py::arg("name"), "The world position of a MuJoCo site or body.")
      .def("forward", &MujocoSim::forward, "Recomputes positions after a reset.")
      .def("lowest_collision_point", &MujocoSim::lowestCollisionPoint, "The lowest point of the colliding geoms but the floor.");
  plantMethods<MujocoSim>(mjs);
#endif
}

}  // namespace idmpc::python
