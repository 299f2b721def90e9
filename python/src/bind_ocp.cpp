// The stage model and the OCP problems: references and weights, residuals and cost sums,
// contacts and their schedule, inequality terms, the inverse- and forward-dynamics problems
// (single shooting, for C/GMRES) and their multiple-shooting transcriptions (for Newton).

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <limits>

#include "common.hpp"
#include "idmpc/error.hpp"
#include "idmpc/ocp/forward_dynamics_ocp.hpp"
#include "idmpc/ocp/forward_dynamics_shooting.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/ocp/multiple_shooting.hpp"

namespace idmpc::python {

namespace {

/// A reference from a Python function of t. The function runs with the GIL taken (the solvers
/// release it, and may call from their worker threads); what it raises, or a value of the
/// wrong shape, is recorded and NaN returned, and the binding that made the call raises it
/// (recordCallbackError).
Reference functionReference(int size, py::function fn) {
  if (size < 0) fail("Reference.function: size must be >= 0, got ", size);
  // The function is released with the GIL held, wherever the last copy of the reference dies.
  std::shared_ptr<py::function> held(new py::function(std::move(fn)), [](py::function* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
  return Reference::function(size, [held, size](double t, Eigen::Ref<VectorX> out) noexcept {
    py::gil_scoped_acquire gil;
    try {
      const py::object value = (*held)(t);
      out = VectorArg(value, "Reference.function", "the value returned", size).ref();
      return;
    } catch (py::error_already_set& e) {
      recordCallbackError(std::string("Reference.function: the Python function raised ") + e.what());
    } catch (const std::exception& e) {
      recordCallbackError(std::string("Reference.function: ") + e.what());
    }
    out.setConstant(std::numeric_limits<double>::quiet_NaN());
  });
}

/// A Reference argument: a Reference, None (empty), or an array (a constant).
Reference referenceArg(py::handle x, const char* function, const char* name) {
  if (x.is_none()) return Reference();
  if (py::isinstance<Reference>(x)) return x.cast<Reference>();
  if (py::isinstance<py::function>(x)) {
    throw py::type_error(std::string(function) + ": argument '" + name +
                         "' is a function; wrap it as idmpc.Reference.function(size, fn)");
  }
  return Reference(VectorArg(x, function, name).copy());
}

/// A weight: a Weight, a number (times the identity of size n), a 1-D array (the diagonal) or a
/// 2-D array (full, symmetric positive semidefinite).
Weight weightArg(py::handle x, int n, const char* function) {
  if (py::isinstance<Weight>(x)) return x.cast<Weight>();
  if (py::isinstance<py::float_>(x) || py::isinstance<py::int_>(x)) return Weight::scaledIdentity(n, x.cast<double>());
  if (py::isinstance<py::array>(x) && py::reinterpret_borrow<py::array>(x).ndim() == 2) {
    return Weight::full(matrixArg(x, function, "weight", n, n));
  }
  return Weight::diagonal(VectorArg(x, function, "weight", n).copy());
}

/// A contact of a schedule by index or by frame name.
int contactArg(const ContactSchedule& s, py::handle c) {
  if (py::isinstance<py::str>(c)) return s.index(c.cast<std::string>());
  return c.cast<int>();
}

/// Throws idmpc::Error unless 0 <= i <= last (the stage accessors index without a check).
int stageIndex(int i, int last, const char* function) {
  if (i < 0 || i > last) fail(function, ": index ", i, " out of range (0 .. ", last, ")");
  return i;
}

/// A Python slice of the entries [begin, begin + n) of a vector.
py::slice span(int begin, int n) { return py::slice(begin, begin + n, 1); }

/// The lists of vectors of a ShootingIterate, as properties of lists of fresh arrays.
template <std::vector<VectorX> ShootingIterate::*member>
void iterateList(py::class_<ShootingIterate>& c, const char* name, const char* doc) {
  c.def_property(
      name,
      [](const ShootingIterate& z) {
        py::list out;
        for (const VectorX& x : z.*member) out.append(toArray(x));
        return out;
      },
      [name](ShootingIterate& z, const py::sequence& values) {
        std::vector<VectorX> next;
        for (const py::handle x : values) next.push_back(VectorArg(x, "ShootingIterate", name).copy());
        z.*member = std::move(next);
      },
      doc);
}

}  // namespace

void bindOcp(py::module_& m) {
  py::class_<Reference>(m, "Reference", "A reference that may vary with time: a constant, a function of t, or samples.")
      .def(py::init([](py::handle value) { return Reference(vec(value, "Reference", "value")); }), py::arg("value"),
           "A constant reference.")
      .def_static("constant", [](py::handle value) { return Reference(vec(value, "Reference.constant", "value")); },
                  py::arg("value"), "A constant reference.")
      .def_static("function", &functionReference, py::arg("size"), py::arg("fn"),
                  "A reference fn(t), a Python function returning `size` floats.")
      .def_static("trajectory",
                  [](std::vector<double> times, py::handle values) {
                    return Reference::trajectory(std::move(times), matrixArg(values, "Reference.trajectory", "values"));
                  },
                  py::arg("times"), py::arg("values"),
                  "Samples at increasing times (values: one column per time), interpolated linearly.")
      .def_property_readonly("size", &Reference::size, "The number of entries.")
      .def("is_time_varying", &Reference::isTimeVarying, "Whether it depends on t.")
      .def("evaluate",
           [](const Reference& r, double t) {
             VectorX out(r.size());
             released([&] { r.evaluate(t, out); });
             return toArray(out);
           },
           py::arg("t"), "The reference at time t.");

  py::class_<Weight>(m, "Weight", "A weight matrix of a quadratic cost term: diagonal or full.")
      .def_static("diagonal", [](py::handle d) { return Weight::diagonal(vec(d, "Weight.diagonal", "d")); }, py::arg("d"),
                  "A diagonal weight (entries >= 0).")
      .def_static("full", [](py::handle W) { return Weight::full(matrixArg(W, "Weight.full", "W")); }, py::arg("W"),
                  "A full weight (symmetric positive semidefinite).")
      .def_static("scaled_identity",
                  [](int n, double s) {
                    if (n < 0) fail("Weight.scaled_identity: n must be >= 0, got ", n);
                    return Weight::scaledIdentity(n, s);
                  },
                  py::arg("n"), py::arg("s"), "s times the n x n identity.")
      .def_property_readonly("size", &Weight::size, "Its dimension.");

  py::enum_<ConfigurationError>(m, "ConfigurationError", "How a configuration error is measured.")
      .value("COORDINATES", ConfigurationError::Coordinates)
      .value("TANGENT", ConfigurationError::Tangent);
  py::enum_<KnotVariable>(m, "KnotVariable", "The knot variable a VariableResidual reads.")
      .value("VELOCITY", KnotVariable::Velocity)
      .value("ACCELERATION", KnotVariable::Acceleration)
      .value("TORQUE", KnotVariable::Torque)
      .value("FORCE", KnotVariable::Force);
  py::enum_<DerivativeMode>(m, "DerivativeMode", "How the stage derivatives are formed.")
      .value("VECTOR_JACOBIAN", DerivativeMode::VectorJacobian)
      .value("FULL_MATRIX", DerivativeMode::FullMatrix);

  py::class_<Residual, std::shared_ptr<Residual>>(m, "Residual", "A residual r(x) of a cost term.")
      .def_property_readonly("dim", &Residual::dim, "Its dimension.")
      .def("describe", &Residual::describe, "A short name for messages.");
  py::class_<ConfigurationResidual, Residual, std::shared_ptr<ConfigurationResidual>>(
      m, "ConfigurationResidual", "r = q - q_ref (COORDINATES, nq) or q (-) q_ref (TANGENT, nv).")
      .def(py::init([](const Model& model, py::handle q_ref, ConfigurationError form) {
             return std::make_shared<ConfigurationResidual>(model, referenceArg(q_ref, "ConfigurationResidual", "q_ref"), form);
           }),
           py::arg("model"), py::arg("q_ref"), py::arg("form") = ConfigurationError::Coordinates, py::keep_alive<1, 2>(),
           "The configuration error against q_ref (an array or a Reference of nq entries).");
  py::class_<VariableResidual, Residual, std::shared_ptr<VariableResidual>>(
      m, "VariableResidual", "r = x - x_ref for x one of v, a, u or f.")
      .def(py::init([](KnotVariable variable, int size, py::handle ref) {
             return std::make_shared<VariableResidual>(variable, size, referenceArg(ref, "VariableResidual", "ref"));
           }),
           py::arg("variable"), py::arg("size"), py::arg("ref") = py::none(),
           "The error of a knot variable of `size` entries against ref (zero when None).");
  py::class_<FramePlacementResidual, Residual, std::shared_ptr<FramePlacementResidual>>(
      m, "FramePlacementResidual", "r = log6(M_ref^-1 oMf): a frame's SE(3) error (6, frame axes).")
      .def(py::init([](const Model& model, const std::string& frame, py::handle M_ref) {
             if (py::isinstance<SE3>(M_ref)) return std::make_shared<FramePlacementResidual>(model, frame, M_ref.cast<SE3>());
             return std::make_shared<FramePlacementResidual>(model, frame, referenceArg(M_ref, "FramePlacementResidual", "M_ref"));
           }),
           py::arg("model"), py::arg("frame"), py::arg("M_ref"), py::keep_alive<1, 2>(),
           "The placement error of `frame` against an SE3, or a Reference of 7 entries [p; quaternion xyzw].");
  py::class_<FrameTranslationResidual, Residual, std::shared_ptr<FrameTranslationResidual>>(
      m, "FrameTranslationResidual", "r = p(q) - p_ref: a frame origin's position error (3, world).")
      .def(py::init([](const Model& model, const std::string& frame, py::handle p_ref) {
             return std::make_shared<FrameTranslationResidual>(model, frame, referenceArg(p_ref, "FrameTranslationResidual", "p_ref"));
           }),
           py::arg("model"), py::arg("frame"), py::arg("p_ref"), py::keep_alive<1, 2>(),
           "The position error of `frame` against p_ref (3 entries).");
  py::class_<FrameVelocityResidual, Residual, std::shared_ptr<FrameVelocityResidual>>(
      m, "FrameVelocityResidual", "r = V(q, v) - V_ref: a frame's spatial velocity error in its own axes (6).")
      .def(py::init([](const Model& model, const std::string& frame, py::handle V_ref) {
             return std::make_shared<FrameVelocityResidual>(model, frame, referenceArg(V_ref, "FrameVelocityResidual", "V_ref"));
           }),
           py::arg("model"), py::arg("frame"), py::arg("V_ref") = py::none(), py::keep_alive<1, 2>(),
           "The velocity error of `frame` against V_ref (zero when None).");
  py::class_<CenterOfMassResidual, Residual, std::shared_ptr<CenterOfMassResidual>>(
      m, "CenterOfMassResidual", "r = c(q) - c_ref: the centre of mass's position error (3, world).")
      .def(py::init([](const Model& model, py::handle c_ref) {
             return std::make_shared<CenterOfMassResidual>(model, referenceArg(c_ref, "CenterOfMassResidual", "c_ref"));
           }),
           py::arg("model"), py::arg("c_ref"), py::keep_alive<1, 2>(), "The centre of mass error against c_ref.");
  m.def("placement_to_vector", [](const SE3& M) { return toArray(placementToVector(M)); }, py::arg("M"),
        "A placement as the 7 entries [p; quaternion xyzw] of a placement Reference.");
  m.def("placement_from_vector", [](py::handle x) { return placementFromVector(VectorArg(x, "placement_from_vector", "x", 7)); },
        py::arg("x"), "The placement of such a 7-vector.");

  py::class_<CostSum>(m, "CostSum", "A weighted sum of named cost terms w * 1/2 r^T W r.")
      .def(py::init<>(), "An empty sum.")
      .def("add",
           [](CostSum& c, std::string name, std::shared_ptr<Residual> r, py::handle weight, double scale) {
             if (!r) throw py::type_error("CostSum.add: argument 'residual' must be a Residual, got None");
             c.add(std::move(name), r, weightArg(weight, r->dim(), "CostSum.add"), scale);
           },
           py::arg("name"), py::arg("residual"), py::arg("weight"), py::arg("scale") = 1.0, py::keep_alive<1, 3>(),
           "Adds scale * 1/2 r^T W r; weight: a Weight, a number (times the identity), a diagonal or a matrix.")
      .def("__len__", &CostSum::size, "The number of terms.")
      .def("names",
           [](const CostSum& c) {
             std::vector<std::string> out;
             for (size_t k = 0; k < c.size(); ++k) out.push_back(c.name(k));
             return out;
           },
           "The terms' names, in order.");

  py::class_<Contact>(m, "Contact", "A contact of the horizon: a frame held at a reference (point or surface).")
      .def(py::init([](std::string frame, ContactType type, py::handle p_ref, py::handle M_ref) {
             Contact c;
             c.frame = std::move(frame);
             c.type = type;
             if (!p_ref.is_none()) c.p_ref = vec3Arg(p_ref, "Contact", "p_ref");
             if (!M_ref.is_none()) c.M_ref = M_ref.cast<SE3>();
             return c;
           }),
           py::arg("frame"), py::arg("type") = ContactType::Point, py::arg("p_ref") = py::none(),
           py::arg("M_ref") = py::none(), "A contact at `frame`, held at p_ref (point) or M_ref (surface).")
      .def_readwrite("frame", &Contact::frame, "The frame's name.")
      .def_readwrite("type", &Contact::type, "Point or surface.")
      .def_property("p_ref", [](const Contact& c) { return toArray(c.p_ref); },
                    [](Contact& c, py::handle p) { c.p_ref = vec3Arg(p, "Contact.p_ref", "value"); }, "The point reference.")
      .def_readwrite("M_ref", &Contact::M_ref, "The surface reference.");
  py::class_<Baumgarte>(m, "Baumgarte", "Baumgarte's stabilisation Psi = psi_a + k_v psi_v + k_q psi.")
      .def(py::init([](double k_v, double k_q) { return Baumgarte{k_v, k_q}; }), py::arg("k_v") = 0.0, py::arg("k_q") = 0.0,
           "The gains on the velocity and position errors.")
      .def_readwrite("k_v", &Baumgarte::k_v, "The velocity gain.")
      .def_readwrite("k_q", &Baumgarte::k_q, "The position gain.");

  py::class_<ContactSchedule>(m, "ContactSchedule", "Which contacts are active at each stage, and where. Contacts by index or frame name.")
      .def_property_readonly("num_stages", &ContactSchedule::numStages, "N.")
      .def_property_readonly("num_contacts", &ContactSchedule::numContacts, "The declared contacts.")
      .def_property_readonly("dim", &ContactSchedule::dim, "The entries of f over all declared contacts.")
      .def("offset", [](const ContactSchedule& s, py::handle c) { return s.offset(contactArg(s, c)); }, py::arg("contact"),
           "The offset of a contact in a stage's f.")
      .def("index", &ContactSchedule::index, py::arg("frame"), "The index of the contact on a frame.")
      .def("contact", [](const ContactSchedule& s, py::handle c) { return s.contact(contactArg(s, c)); }, py::arg("contact"),
           "A declared contact.")
      .def("active", [](const ContactSchedule& s, int stage, py::handle c) { return s.active(stage, contactArg(s, c)); },
           py::arg("stage"), py::arg("contact"), "Whether a contact is active at a stage.")
      .def("set_active",
           [](ContactSchedule& s, py::handle stage, py::handle c, bool on) {
             if (stage.is_none()) {
               s.setActive(contactArg(s, c), on);
             } else {
               const int i = stage.cast<int>();
               if (i < 0 || i >= s.numStages()) fail("ContactSchedule.set_active: stage ", i, " out of range (N = ", s.numStages(), ")");
               s.setActive(i, contactArg(s, c), on);
             }
           },
           py::arg("stage"), py::arg("contact"), py::arg("on"), "Activates a contact at a stage (None: every stage).")
      .def("num_active", &ContactSchedule::numActive, py::arg("stage"), "The active contacts at a stage.")
      .def("point_reference",
           [](const ContactSchedule& s, int stage, py::handle c) { return toArray(s.pointReference(stage, contactArg(s, c))); },
           py::arg("stage"), py::arg("contact"), "A point contact's reference at a stage.")
      .def("set_point_reference",
           [](ContactSchedule& s, py::handle stage, py::handle c, py::handle p) {
             const Vec3 x = vec3Arg(p, "ContactSchedule.set_point_reference", "p");
             if (stage.is_none()) {
               s.setPointReference(contactArg(s, c), x);
             } else {
               s.setPointReference(stage.cast<int>(), contactArg(s, c), x);
             }
           },
           py::arg("stage"), py::arg("contact"), py::arg("p"), "Sets a point contact's reference (stage None: every stage).")
      .def("surface_reference",
           [](const ContactSchedule& s, int stage, py::handle c) { return s.surfaceReference(stage, contactArg(s, c)); },
           py::arg("stage"), py::arg("contact"), "A surface contact's reference at a stage.")
      .def("set_surface_reference",
           [](ContactSchedule& s, py::handle stage, py::handle c, const SE3& M) {
             if (stage.is_none()) {
               s.setSurfaceReference(contactArg(s, c), M);
             } else {
               s.setSurfaceReference(stage.cast<int>(), contactArg(s, c), M);
             }
           },
           py::arg("stage"), py::arg("contact"), py::arg("M"), "Sets a surface contact's reference (stage None: every stage).");

  // Inequality terms g(x) >= 0 (docs/inequalities.md).
  py::enum_<LimitRange>(m, "LimitRange", "The hard <limit> range or the soft <safety_controller> range.")
      .value("HARD", LimitRange::Hard)
      .value("SOFT", LimitRange::Soft);
  py::enum_<FrictionConeForm>(m, "FrictionConeForm", "A pyramid inscribed in the cone, or a smooth inner cone.")
      .value("PYRAMID", FrictionConeForm::Pyramid)
      .value("SMOOTH", FrictionConeForm::Smooth);
  bindConstraints(m);
  py::class_<JointPositionLimits, InequalityConstraint, std::shared_ptr<JointPositionLimits>>(
      m, "JointPositionLimits", "The joints' position limits.")
      .def(py::init<const Model&, LimitRange>(), py::arg("model"), py::arg("range") = LimitRange::Hard, py::keep_alive<1, 2>(),
           "q within the model's hard or soft range, for every bounded 1-dof joint.");
  py::class_<JointVelocityLimits, InequalityConstraint, std::shared_ptr<JointVelocityLimits>>(
      m, "JointVelocityLimits", "The joints' velocity limits.")
      .def(py::init<const Model&>(), py::arg("model"), py::keep_alive<1, 2>(), "|v_j| <= the model's velocity limits.");
  py::class_<TorqueLimits, InequalityConstraint, std::shared_ptr<TorqueLimits>>(m, "TorqueLimits",
                                                                               "The actuated joints' torque limits.")
      .def(py::init([](const Model& model, py::handle limit) {
             return limit.is_none() ? std::make_shared<TorqueLimits>(model)
                                    : std::make_shared<TorqueLimits>(model, limit.cast<double>());
           }),
           py::arg("model"), py::arg("limit") = py::none(), py::keep_alive<1, 2>(),
           "|u_j| <= the model's efforts, or <= limit on every actuated dof.");
  py::class_<UnilateralContactForce, InequalityConstraint, std::shared_ptr<UnilateralContactForce>>(
      m, "UnilateralContactForce", "f_z >= 0 at a point contact.")
      .def(py::init<const std::vector<Contact>&, const std::string&>(), py::arg("contacts"), py::arg("frame"),
           "The normal force of the contact at `frame` among the stage's declared contacts.");
  py::class_<FrictionCone, InequalityConstraint, std::shared_ptr<FrictionCone>>(m, "FrictionCone",
                                                                               "A friction cone at a point contact.")
      .def(py::init<const std::vector<Contact>&, const std::string&, double, FrictionConeForm, int, double>(),
           py::arg("contacts"), py::arg("frame"), py::arg("mu"), py::arg("form") = FrictionConeForm::Pyramid,
           py::arg("faces") = 4, py::arg("eps") = 1e-3, "||f_t|| <= mu f_z, approximated from inside.")
      .def_property_readonly("mu", &FrictionCone::mu, "The friction coefficient.");
  py::class_<RelaxedBarrier>(m, "RelaxedBarrier", "The relaxed log barrier by which C/GMRES holds inequality terms.")
      .def(py::init([](double weight, double delta) { return RelaxedBarrier{weight, delta}; }),
           py::arg("weight") = RelaxedBarrier{}.weight, py::arg("delta") = RelaxedBarrier{}.delta,
           "The barrier's weight and the g below which it is quadratic.")
      .def_readwrite("weight", &RelaxedBarrier::weight, "The weight.")
      .def_readwrite("delta", &RelaxedBarrier::delta, "The switch to the quadratic.");

  // The problems.
  py::class_<StageLayout>(m, "StageLayout", "The offsets and sizes of the blocks of one stage of U (inverse dynamics).")
      .def_readonly("a", &StageLayout::a, "Offset of a_i.")
      .def_readonly("f", &StageLayout::f, "Offset of f_i.")
      .def_readonly("eta", &StageLayout::eta, "Offset of eta_i.")
      .def_readonly("nu", &StageLayout::nu, "Offset of nu_i.")
      .def_readonly("mu", &StageLayout::mu, "Offset of mu_i.")
      .def_readonly("na", &StageLayout::na, "Size of a_i.")
      .def_readonly("nf", &StageLayout::nf, "Size of f_i.")
      .def_readonly("neta", &StageLayout::neta, "Size of eta_i.")
      .def_readonly("nnu", &StageLayout::nnu, "Size of nu_i.")
      .def_readonly("nmu", &StageLayout::nmu, "Size of mu_i.")
      .def_readonly("size", &StageLayout::size, "The stage's size.");
  py::class_<ResidualNorms>(m, "ResidualNorms", "Norms of F: total, Baumgarte rows, the others, the passive rows.")
      .def_readonly("total", &ResidualNorms::total, "||F||.")
      .def_readonly("baumgarte", &ResidualNorms::baumgarte, "Of the Baumgarte rows (20).")
      .def_readonly("without_baumgarte", &ResidualNorms::without_baumgarte, "Of the other rows.")
      .def_readonly("passive", &ResidualNorms::passive, "Of the passive rows (21).");

  py::class_<OcpProblem>(m, "OcpProblem", "An optimal control problem as a solver sees it: F(U, x, t) and the sizes.")
      .def_property_readonly("dim_u", &OcpProblem::dimU, "The size of U (and F).")
      .def_property_readonly("dim_x", &OcpProblem::dimX, "The size of x = [q; v].")
      .def("residual",
           [](OcpProblem& p, double t, py::handle x, double horizon, py::handle U) {
             const VectorX xv = vec(x, "residual", "x", p.dimX()), Uv = vec(U, "residual", "U", p.dimU());
             VectorX F(p.dimU());
             released([&] { p.residual(t, xv, horizon, Uv, F); });
             return toArray(F);
           },
           py::arg("t"), py::arg("x"), py::arg("horizon"), py::arg("U"), "F(U, x, t) over a horizon of this length.")
      .def("predict_state",
           [](OcpProblem& p, py::handle x, py::handle U, double h) {
             VectorX next(p.dimX());
             p.predictState(vec(x, "predict_state", "x", p.dimX()), vec(U, "predict_state", "U", p.dimU()), h, next);
             return toArray(next);
           },
           py::arg("x"), py::arg("U"), py::arg("h"), "x (+) h xdot along the solution U.")
      .def("applied_torque",
           [](OcpProblem& p, py::handle x, py::handle U) {
             return toArray(p.appliedTorque(vec(x, "applied_torque", "x", p.dimX()), vec(U, "applied_torque", "U", p.dimU())));
           },
           py::arg("x"), py::arg("U"), "The generalized torque (nv) to apply for U at x, passive entries zero.");

  py::class_<InverseDynamicsOcpSettings>(m, "InverseDynamicsOcpSettings", "The settings of InverseDynamicsOcp.")
      .def(py::init<>(), "The defaults.")
      .def_readwrite("N", &InverseDynamicsOcpSettings::N, "The stages.")
      .def_property(
          "contacts", [](const InverseDynamicsOcpSettings& s) { return py::tuple(py::cast(s.contacts)); },
          [](InverseDynamicsOcpSettings& s, std::vector<Contact> c) { s.contacts = std::move(c); },
          "The declared contacts: assign a list of Contact (reading gives a tuple, a copy).")
      .def_readwrite("baumgarte", &InverseDynamicsOcpSettings::baumgarte, "Baumgarte's gains.")
      .def_readwrite("derivatives", &InverseDynamicsOcpSettings::derivatives, "How derivatives are formed.")
      .def_readwrite("terminal_ramp", &InverseDynamicsOcpSettings::terminal_ramp, "The terminal cost's ramp (s).")
      .def_readwrite("threads", &InverseDynamicsOcpSettings::threads,
                     "Threads for the stage evaluations (0: all; lowered to the cores and N).")
      .def_readwrite("barrier", &InverseDynamicsOcpSettings::barrier, "C/GMRES's relaxed barrier.");

  const auto id_block = [](const InverseDynamicsOcp& p, int i, const std::string& block, py::handle contact) {
    if (i < 0 || i >= p.N()) fail("InverseDynamicsOcp.block: stage ", i, " out of range (N = ", p.N(), ")");
    const StageLayout& l = p.layout();
    const int base = i * l.size;
    if (!contact.is_none()) {
      if (block != "f" && block != "eta") fail("InverseDynamicsOcp.block: a contact goes with block 'f' or 'eta', not '", block, "'");
      const ContactSchedule& s = p.contactSchedule();
      const int c = contactArg(s, contact);
      return span(base + (block == "f" ? l.f : l.eta) + s.offset(c), contactDim(s.contact(c).type));
    }
    if (block == "a") return span(base + l.a, l.na);
    if (block == "f") return span(base + l.f, l.nf);
    if (block == "eta") return span(base + l.eta, l.neta);
    if (block == "nu") return span(base + l.nu, l.nnu);
    if (block == "mu") return span(base + l.mu, l.nmu);
    fail("InverseDynamicsOcp.block: unknown block '", block, "' (a, f, eta, nu or mu)");
  };
  py::class_<InverseDynamicsOcp, OcpProblem>(
      m, "InverseDynamicsOcp", py::dynamic_attr(),
      "The inverse-dynamics formulation: per stage U_i = [a_i, f_i, eta_i, nu_i, mu_i], RNEA as an equality.")
      .def(py::init([](const Model& model, const CostSum& stage, const CostSum& terminal, InverseDynamicsOcpSettings s,
                       std::vector<std::shared_ptr<InequalityConstraint>> inequalities,
                       std::vector<std::shared_ptr<EqualityConstraint>> constraints) {
             InequalityConstraints ineq(inequalities.begin(), inequalities.end());
             EqualityConstraints eq(constraints.begin(), constraints.end());
             return released([&] {
               return std::make_unique<InverseDynamicsOcp>(model, stage, terminal, std::move(s), std::move(eq), std::move(ineq));
             });
           }),
           py::arg("model"), py::arg("stage_cost"), py::arg("terminal_cost"), py::arg("settings") = InverseDynamicsOcpSettings{},
           py::arg("inequalities") = std::vector<std::shared_ptr<InequalityConstraint>>{},
           py::arg("constraints") = std::vector<std::shared_ptr<EqualityConstraint>>{}, py::keep_alive<1, 2>(),
           py::keep_alive<1, 3>(), py::keep_alive<1, 4>(), py::keep_alive<1, 6>(), py::keep_alive<1, 7>(),
           "The problem on `model` with these costs, settings, inequality terms and user equalities.")
      .def_property_readonly("N", &InverseDynamicsOcp::N, "The stages.")
      .def_property_readonly("layout", &InverseDynamicsOcp::layout, "The blocks of one stage of U.")
      .def_property_readonly("threads", &InverseDynamicsOcp::threads, "The threads of the stage evaluations.")
      .def("block", id_block, py::arg("stage"), py::arg("block"), py::arg("contact") = py::none(),
           "The slice of U (or F) of a stage's block 'a', 'f', 'eta', 'nu' or 'mu' (f, eta of one contact if given): "
           "U[ocp.block(i, 'a')] reads or writes it in place.")
      .def("set_disturbance",
           [](InverseDynamicsOcp& p, py::handle d) { p.setDisturbance(vec(d, "set_disturbance", "d", p.model().nv)); },
           py::arg("d"), "A known generalized force d (nv) on the robot: every stage's u = ID - d.")
      .def("disturbance", [](const InverseDynamicsOcp& p) { return toArray(p.disturbance()); }, "The disturbance d.")
      .def("augmented_cost",
           [](InverseDynamicsOcp& p, double t, py::handle x, double horizon, py::handle U) {
             const VectorX xv = vec(x, "augmented_cost", "x", p.dimX()), Uv = vec(U, "augmented_cost", "U", p.dimU());
             return released([&] { return p.augmentedCost(t, xv, horizon, Uv); });
           },
           py::arg("t"), py::arg("x"), py::arg("horizon"), py::arg("U"),
           "The augmented cost (23) with the state eliminated: its gradient in a_i, f_i is dtau times rows (28), (30).")
      .def("torque",
           [](InverseDynamicsOcp& p, py::handle q, py::handle v, py::handle U) {
             const int nq = p.model().nq, nv = p.model().nv;
             return toArray(p.torque(VectorArg(q, "torque", "q", nq), VectorArg(v, "torque", "v", nv), vec(U, "torque", "U", p.dimU())));
           },
           py::arg("q"), py::arg("v"), py::arg("U"), "Eq. (33): ID(q, v, a_0, f_0), all nv entries.")
      .def("residual_norms",
           [](const InverseDynamicsOcp& p, py::handle F) { return p.residualNorms(vec(F, "residual_norms", "F", p.dimU())); },
           py::arg("F"), "The norms of F's blocks.")
      .def("q", [](const InverseDynamicsOcp& p, int i) { return toArray(p.q(stageIndex(i, p.N(), "InverseDynamicsOcp.q"))); }, py::arg("i"), "q_i of the last rollout.")
      .def("v", [](const InverseDynamicsOcp& p, int i) { return toArray(p.v(stageIndex(i, p.N(), "InverseDynamicsOcp.v"))); }, py::arg("i"), "v_i of the last rollout.")
      .def("u", [](const InverseDynamicsOcp& p, int i) { return toArray(p.u(stageIndex(i, p.N() - 1, "InverseDynamicsOcp.u"))); }, py::arg("i"), "u_i of the last evaluation.")
      .def("contact_error", [](const InverseDynamicsOcp& p, int i) { return toArray(p.contactError(stageIndex(i, p.N() - 1, "InverseDynamicsOcp.contact_error"))); }, py::arg("i"),
           "The contact error psi of stage i.")
      .def("max_contact_error", &InverseDynamicsOcp::maxContactError, "max_i ||psi_i||.")
      .def("contact_schedule", py::overload_cast<>(&InverseDynamicsOcp::contactSchedule), py::return_value_policy::reference_internal,
           "The contact schedule, changeable between evaluations.");

  py::class_<ForwardDynamicsOcpSettings>(m, "ForwardDynamicsOcpSettings", "The settings of ForwardDynamicsOcp.")
      .def(py::init<>(), "The defaults.")
      .def_readwrite("N", &ForwardDynamicsOcpSettings::N, "The stages.")
      .def_readwrite("acceleration_weight", &ForwardDynamicsOcpSettings::acceleration_weight, "Q_a of eq. (40).")
      .def_readwrite("derivatives", &ForwardDynamicsOcpSettings::derivatives, "How derivatives are formed.")
      .def_readwrite("terminal_ramp", &ForwardDynamicsOcpSettings::terminal_ramp, "The terminal cost's ramp (s).")
      .def_readwrite("barrier", &ForwardDynamicsOcpSettings::barrier, "C/GMRES's relaxed barrier.");
  py::class_<ForwardDynamicsOcp, OcpProblem>(m, "ForwardDynamicsOcp", py::dynamic_attr(),
                                             "The forward-dynamics formulation: per stage U_i = [u_i, mu_i], ABA in the rollout.")
      .def(py::init([](const Model& model, const CostSum& stage, const CostSum& terminal, ForwardDynamicsOcpSettings s,
                       std::vector<std::shared_ptr<InequalityConstraint>> inequalities,
                       std::vector<std::shared_ptr<EqualityConstraint>> constraints) {
             InequalityConstraints ineq(inequalities.begin(), inequalities.end());
             EqualityConstraints eq(constraints.begin(), constraints.end());
             return released([&] {
               return std::make_unique<ForwardDynamicsOcp>(model, stage, terminal, std::move(s), std::move(eq), std::move(ineq));
             });
           }),
           py::arg("model"), py::arg("stage_cost"), py::arg("terminal_cost"), py::arg("settings") = ForwardDynamicsOcpSettings{},
           py::arg("inequalities") = std::vector<std::shared_ptr<InequalityConstraint>>{},
           py::arg("constraints") = std::vector<std::shared_ptr<EqualityConstraint>>{}, py::keep_alive<1, 2>(),
           py::keep_alive<1, 3>(), py::keep_alive<1, 4>(), py::keep_alive<1, 6>(), py::keep_alive<1, 7>(),
           "The problem on `model` with these costs (on q, v, a = FD and u), settings, inequality terms and user equalities.")
      .def_property_readonly("N", &ForwardDynamicsOcp::N, "The stages.")
      .def_property_readonly("nu", &ForwardDynamicsOcp::nu, "The actuated torques per stage.")
      .def_property_readonly("stage_size", &ForwardDynamicsOcp::stageSize, "The size of one stage of U.")
      .def("block",
           [](const ForwardDynamicsOcp& p, int i, const std::string& block) {
             if (i < 0 || i >= p.N()) fail("ForwardDynamicsOcp.block: stage ", i, " out of range (N = ", p.N(), ")");
             if (block == "u") return span(i * p.stageSize(), p.nu());
             if (block == "mu") return span(i * p.stageSize() + p.nu(), p.stageSize() - p.nu());
             fail("ForwardDynamicsOcp.block: unknown block '", block, "' (u or mu)");
           },
           py::arg("stage"), py::arg("block"), "The slice of U (or F) of a stage's block 'u' or 'mu'.")
      .def("augmented_cost",
           [](ForwardDynamicsOcp& p, double t, py::handle x, double horizon, py::handle U) {
             const VectorX xv = vec(x, "augmented_cost", "x", p.dimX()), Uv = vec(U, "augmented_cost", "U", p.dimU());
             return released([&] { return p.augmentedCost(t, xv, horizon, Uv); });
           },
           py::arg("t"), py::arg("x"), py::arg("horizon"), py::arg("U"),
           "The reduced augmented cost: its gradient in u_i is dtau times the rows of F_i.")
      .def("torque", [](ForwardDynamicsOcp& p, py::handle U) { return toArray(p.torque(vec(U, "torque", "U", p.dimU()))); },
           py::arg("U"), "S^T u_0 (nv).")
      .def("q", [](const ForwardDynamicsOcp& p, int i) { return toArray(p.q(stageIndex(i, p.N(), "ForwardDynamicsOcp.q"))); }, py::arg("i"), "q_i of the last rollout.")
      .def("v", [](const ForwardDynamicsOcp& p, int i) { return toArray(p.v(stageIndex(i, p.N(), "ForwardDynamicsOcp.v"))); }, py::arg("i"), "v_i of the last rollout.")
      .def("a", [](const ForwardDynamicsOcp& p, int i) { return toArray(p.a(stageIndex(i, p.N() - 1, "ForwardDynamicsOcp.a"))); }, py::arg("i"), "a_i = FD of the last rollout.");

  // Multiple shooting, for the Newton solver.
  py::enum_<HessianMode>(m, "HessianMode", "The stage Hessians of the Newton linearisation.")
      .value("GAUSS_NEWTON", HessianMode::GaussNewton)
      .value("LAGRANGIAN_DIFFERENCES", HessianMode::LagrangianDifferences);
  py::class_<ShootingIterate> iterate(m, "ShootingIterate",
                                      "The primal variables of a multiple-shooting problem: per knot q, v; per stage a, f, u, "
                                      "and the interior point's slacks and duals. Lists of arrays (copies).");
  iterate.def(py::init<>(), "An empty iterate; ShootingProblem.create_iterate sizes one.")
      .def("copy", [](const ShootingIterate& z) { return z; }, "A copy.");
  iterateList<&ShootingIterate::q>(iterate, "q", "q_0 .. q_N.");
  iterateList<&ShootingIterate::v>(iterate, "v", "v_0 .. v_N.");
  iterateList<&ShootingIterate::a>(iterate, "a", "a_0 .. a_{N-1} (inverse dynamics).");
  iterateList<&ShootingIterate::f>(iterate, "f", "f_0 .. f_{N-1} (inverse dynamics).");
  iterateList<&ShootingIterate::u>(iterate, "u", "u_0 .. u_{N-1} (forward dynamics).");
  iterateList<&ShootingIterate::slack>(iterate, "slack", "The interior point's slacks per stage.");
  iterateList<&ShootingIterate::dual>(iterate, "dual", "The interior point's duals per stage.");
  py::class_<ShootingProblem::Evaluation>(m, "ShootingEvaluation", "The cost, constraint violation and barrier term at an iterate.")
      .def_readonly("cost", &ShootingProblem::Evaluation::cost, "The objective.")
      .def_readonly("violation", &ShootingProblem::Evaluation::violation, "The l1 norm of the equalities.")
      .def_readonly("barrier", &ShootingProblem::Evaluation::barrier, "The barrier term.");
  py::class_<ShootingProblem>(m, "ShootingProblem", "A multiple-shooting problem, as the Newton solver sees it.")
      .def_property_readonly("N", &ShootingProblem::N, "The stages.")
      .def_property_readonly("threads", &ShootingProblem::threads,
                             "The threads of the stage loop (the request lowered to the cores and N).")
      .def_property_readonly("nx", &ShootingProblem::nx, "The state's tangent size 2 nv.")
      .def_property_readonly("nw", &ShootingProblem::nw, "The stage variables' size.")
      .def_property_readonly("m", &ShootingProblem::m, "The stage equalities.")
      .def_property_readonly("ni", &ShootingProblem::ni, "The inequality rows per stage.")
      .def_property_readonly(
          "affine_inequalities",
          [](const ShootingProblem& p) {
            const std::vector<char>& a = p.affineInequalities();
            return std::vector<bool>(a.begin(), a.end());
          },
          "Per inequality row, whether g is affine in the stage's variables (docs/inequalities.md).")
      .def("create_iterate", &ShootingProblem::createIterate, "An iterate of this problem's sizes (zeros).")
      .def("iterate_at_state",
           [](const ShootingProblem& p, py::handle x) {
             ShootingIterate z = p.createIterate();
             p.iterateAtState(vec(x, "iterate_at_state", "x", p.model().nq + p.model().nv), z);
             return z;
           },
           py::arg("x"), "A cold start: every knot at x, stage variables zero.")
      .def("check_iterate", &ShootingProblem::checkIterate, py::arg("z"), "idmpc.Error if z does not fit or is not finite.")
      .def("evaluate",
           [](ShootingProblem& p, double t, py::handle x, double horizon, const ShootingIterate& z) {
             p.checkIterate(z);
             const VectorX xv = vec(x, "evaluate", "x", p.model().nq + p.model().nv);
             return released([&] { return p.evaluate(t, xv, horizon, z); });
           },
           py::arg("t"), py::arg("x"), py::arg("horizon"), py::arg("z"), "The cost, violation and barrier term at z.")
      .def("applied_torque",
           [](ShootingProblem& p, py::handle x, double delay, const ShootingIterate& z) {
             p.checkIterate(z);
             return toArray(p.appliedTorque(vec(x, "applied_torque", "x", p.model().nq + p.model().nv), delay, z));
           },
           py::arg("x"), py::arg("delay"), py::arg("z"), "Eq. (33) at the measured state (eq. 34 for a delay), passive entries zero.")
      .def("iterate_from_u",
           [](const ShootingProblem& p, py::handle x, double horizon, py::handle U) {
             ShootingIterate z = p.createIterate();
             p.iterateFromU(vec(x, "iterate_from_u", "x", p.model().nq + p.model().nv), horizon, vec(U, "iterate_from_u", "U"), z);
             return z;
           },
           py::arg("x"), py::arg("horizon"), py::arg("U"), "The iterate of a single-shooting solution U at the state x.");
  py::class_<MultipleShootingProblem, ShootingProblem>(m, "MultipleShootingProblem",
                                                       "The inverse-dynamics problem in multiple shooting (w_i = [a_i, f_i]).")
      .def(py::init<const InverseDynamicsOcp&>(), py::arg("ocp"), py::keep_alive<1, 2>(), "The transcription of `ocp`.");
  py::class_<ForwardDynamicsShootingProblem, ShootingProblem>(m, "ForwardDynamicsShootingProblem",
                                                              "The forward-dynamics problem in multiple shooting (w_i = u_i).")
      .def(py::init<const ForwardDynamicsOcp&, int>(), py::arg("ocp"), py::arg("threads") = 1, py::keep_alive<1, 2>(),
           "The transcription of `ocp`.");
}

}  // namespace idmpc::python
