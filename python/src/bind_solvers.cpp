// The solvers and the controller: C/GMRES, the Newton solver and its real-time iteration, and
// NmpcController around either. Long calls release the GIL.

#include <pybind11/stl.h>

#include "common.hpp"
#include "idmpc/error.hpp"
#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/solvers/cgmres_solver.hpp"
#include "idmpc/solvers/newton_mpc.hpp"
#include "idmpc/solvers/newton_solver.hpp"
#include "idmpc/solvers/solver_factory.hpp"

namespace idmpc::python {

namespace {

/// What NmpcController.update returns: ControlOutput with the torque copied.
struct PyControlOutput {
  py::array_t<double> torque;
  ControlStatus status;
  SolverStatus solver_status;
  double update_ms, residual_norm;
  int iterations;
};

/// A state argument of the control loop: anything numeric is taken (converted to float64, any
/// shape flattened), so that a wrong size or a NaN reaches the controller, which answers with a
/// status and the safe torque instead of an exception (docs/python.md). Only a value that is not
/// numbers at all raises TypeError.
VectorX measurement(py::handle x, const char* name) {
  if (x.is_none()) throw py::type_error(std::string("NmpcController.update: argument '") + name + "' is None");
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  if (!a) throw py::type_error(std::string("NmpcController.update: argument '") + name + "' is not numbers");
  return Eigen::Map<const VectorX>(a.data(), a.size());
}

}  // namespace

void bindSolvers(py::module_& m) {
  py::enum_<SolverStatus>(m, "SolverStatus", "How a solver update ended.")
      .value("OK", SolverStatus::Ok)
      .value("NOT_INITIALIZED", SolverStatus::NotInitialized)
      .value("NOT_CONVERGED", SolverStatus::NotConverged)
      .value("NON_FINITE", SolverStatus::NonFinite)
      .value("DIVERGED", SolverStatus::Diverged);
  py::enum_<Orthogonalization>(m, "Orthogonalization", "The Krylov basis's orthogonalisation in GMRES.")
      .value("MODIFIED", Orthogonalization::Modified)
      .value("CLASSICAL_TWICE", Orthogonalization::ClassicalTwice);

  py::class_<MpcSolver>(m, "MpcSolver", "What NmpcController needs of a solver: one update per control period.")
      .def_property_readonly("dim_x", &MpcSolver::dimX, "The size of x = [q; v].")
      .def("initialized", &MpcSolver::initialized, "Whether the solver has a solution.")
      .def("horizon", &MpcSolver::horizon, py::arg("t"), "The horizon length at time t (eq. 37).")
      .def("update",
           [](MpcSolver& s, double t, py::handle x) {
             const VectorX xv = vec(x, "update", "x", s.dimX());
             return released([&] { return s.update(t, xv); });
           },
           py::arg("t"), py::arg("x"), "One update at the measured state x; a status, never an exception for numerics.")
      .def("applied_torque",
           [](MpcSolver& s, py::handle x, double delay) { return toArray(s.appliedTorque(vec(x, "applied_torque", "x", s.dimX()), delay)); },
           py::arg("x"), py::arg("delay") = 0.0, "Eq. (33) of the solution at x, after `delay` by eq. (34); passive entries zero.")
      .def_property_readonly("residual_norm", &MpcSolver::residualNorm, "The optimality residual at the last update's start.")
      .def_property_readonly("last_iterations", &MpcSolver::lastIterations, "The inner iterations of the last update.");

  py::class_<HorizonLaw>(m, "HorizonLaw", "Eq. (37): T(t) = max(floor, Tf (1 - exp(-alpha t))); alpha = 0: Tf.")
      .def(py::init<>(), "Tf = 1 s, alpha = 1 / s, floor = 0.")
      .def_readwrite("Tf", &HorizonLaw::Tf, "The final horizon length, s.")
      .def_readwrite("alpha", &HorizonLaw::alpha, "The growth rate, 1/s (0: fixed).")
      .def_readwrite("floor", &HorizonLaw::floor, "The shortest horizon, s.")
      .def("at", &HorizonLaw::at, py::arg("t"), "T(t).");
  py::class_<CGmresSettings>(m, "CGmresSettings", "The settings of the C/GMRES method.")
      .def(py::init<>(), "The defaults.")
      .def_readwrite("sampling_period", &CGmresSettings::sampling_period, "dt of (36), s.")
      .def_readwrite("h", &CGmresSettings::h, "The forward-difference step.")
      .def_readwrite("zeta", &CGmresSettings::zeta, "The stabilisation (0: 1 / sampling_period).")
      .def_readwrite("kmax", &CGmresSettings::kmax, "GMRES iterations per update.")
      .def_readwrite("horizon", &CGmresSettings::horizon, "The horizon law of eq. (37).")
      .def_readwrite("orthogonalization", &CGmresSettings::orthogonalization, "Of the Krylov basis.")
      .def_readwrite("newton_max_iterations", &CGmresSettings::newton_max_iterations, "Of the initialisation.")
      .def_readwrite("newton_tolerance", &CGmresSettings::newton_tolerance, "Of the initialisation.")
      .def_readwrite("newton_kmax", &CGmresSettings::newton_kmax, "GMRES iterations of the initialisation (0: the size).")
      .def_readwrite("divergence_threshold", &CGmresSettings::divergence_threshold, "||F|| past which the solution is lost.");
  py::class_<CGmresSolver, MpcSolver>(m, "CGmresSolver", "The continuation/GMRES method (Ohtsuka 2004) on an OcpProblem.")
      .def(py::init<OcpProblem&, CGmresSettings>(), py::arg("ocp"), py::arg("settings") = CGmresSettings{},
           py::keep_alive<1, 2>(), "A solver of `ocp`.")
      .def_property_readonly("dim_u", &CGmresSolver::dimU, "The size of U.")
      .def("initialize",
           [](CGmresSolver& s, double t0, py::handle x0, py::handle U0) {
             const VectorX x = vec(x0, "initialize", "x0", s.dimX());
             const VectorX U = U0.is_none() ? VectorX(VectorX::Zero(s.dimU())) : vec(U0, "initialize", "U0", s.dimU());
             return released([&] { return s.initialize(t0, x, U); });
           },
           py::arg("t0"), py::arg("x0"), py::arg("U0") = py::none(), "Newton-GMRES on F(U, x0, t0) = 0 from U0 (zeros if None).")
      .def("set_solution", [](CGmresSolver& s, py::handle U) { s.setSolution(vec(U, "set_solution", "U", s.dimU())); },
           py::arg("U"), "Sets the solution without solving.")
      .def_property_readonly("solution", [](const CGmresSolver& s) { return toArray(s.solution()); }, "U.")
      .def_property_readonly("solution_rate", [](const CGmresSolver& s) { return toArray(s.solutionRate()); }, "Udot.")
      .def_property_readonly("residual", [](const CGmresSolver& s) { return toArray(s.residual()); }, "F at the last update's start.")
      .def_property_readonly("last_gmres_relative_residual", &CGmresSolver::lastGmresRelativeResidual,
                             "||b - A Udot|| / ||b|| of the last GMRES solve.");

  py::class_<NewtonSettings>(m, "NewtonSettings", "The settings of the Newton solver and its interior point.")
      .def(py::init<>(), "The defaults.")
      .def_readwrite("max_iterations", &NewtonSettings::max_iterations, "Of solve().")
      .def_readwrite("kkt_tolerance", &NewtonSettings::kkt_tolerance, "solve() stops below it.")
      .def_readwrite("armijo", &NewtonSettings::armijo, "Sufficient decrease.")
      .def_readwrite("backtracking", &NewtonSettings::backtracking, "Step reduction per trial.")
      .def_readwrite("min_step", &NewtonSettings::min_step, "The line search's smallest step.")
      .def_readwrite("penalty_margin", &NewtonSettings::penalty_margin, "rho = margin * max |multiplier|.")
      .def_readwrite("regularization", &NewtonSettings::regularization, "Added to the stage Hessians' diagonal.")
      .def_readwrite("hessian", &NewtonSettings::hessian, "The stage Hessians.")
      .def_readwrite("barrier", &NewtonSettings::barrier, "The barrier parameter (real time; solve()'s first).")
      .def_readwrite("barrier_min", &NewtonSettings::barrier_min, "solve()'s smallest barrier (0: kkt_tolerance / 10).")
      .def_readwrite("barrier_decrease", &NewtonSettings::barrier_decrease, "The barrier's linear decrease.")
      .def_readwrite("barrier_superlinear", &NewtonSettings::barrier_superlinear, "The barrier's superlinear decrease.")
      .def_readwrite("barrier_kappa", &NewtonSettings::barrier_kappa, "Decrease when the KKT residual < kappa mu.")
      .def_readwrite("fraction_to_boundary", &NewtonSettings::fraction_to_boundary, "tau of the fraction-to-the-boundary rule.");
  py::class_<NewtonSolver>(m, "NewtonSolver", "Newton iterations with the Riccati recursion and a line search (docs/newton.md).")
      .def(py::init<ShootingProblem&, NewtonSettings>(), py::arg("problem"), py::arg("settings") = NewtonSettings{},
           py::keep_alive<1, 2>(), "A solver of `problem`.")
      .def("solve",
           [](NewtonSolver& s, double t, py::handle x, double horizon, ShootingIterate& z) {
             const VectorX xv = vec(x, "solve", "x");
             // On a copy: no other Python thread may see z half-written while the GIL is released.
             ShootingIterate work = z;
             const SolverStatus status = released([&] { return s.solve(t, xv, horizon, work); });
             z = std::move(work);
             return status;
           },
           py::arg("t"), py::arg("x"), py::arg("horizon"), py::arg("z"), "Iterates from z (updated in place) to a KKT point.")
      .def_property_readonly("kkt_history", &NewtonSolver::kktHistory, "The KKT residual at each iteration's start.")
      .def_property_readonly("step_history", &NewtonSolver::stepHistory, "The step length of each iteration.")
      .def_property_readonly("iterations", &NewtonSolver::iterations, "The iterations of the last solve().")
      .def("kkt_residual", py::overload_cast<>(&NewtonSolver::kktResidual, py::const_), "The last KKT residual.")
      .def_property_readonly("barrier", &NewtonSolver::barrier, "The barrier parameter of the last iteration.");

  py::class_<NewtonMpcSettings>(m, "NewtonMpcSettings", "The settings of the Newton real-time iteration.")
      .def(py::init<>(), "The defaults.")
      .def_readwrite("sampling_period", &NewtonMpcSettings::sampling_period, "The control period, s.")
      .def_readwrite("horizon", &NewtonMpcSettings::horizon, "The horizon law of eq. (37).")
      .def_readwrite("iterations", &NewtonMpcSettings::iterations, "Newton iterations per update.")
      .def_readwrite("line_search", &NewtonMpcSettings::line_search, "Whether the updates search.")
      .def_readwrite("hessian", &NewtonMpcSettings::hessian, "The updates' Hessians.")
      .def_readwrite("initialization", &NewtonMpcSettings::initialization, "The offline solve's settings.")
      .def_readwrite("divergence_threshold", &NewtonMpcSettings::divergence_threshold, "KKT residual past which the solution is lost.");
  py::class_<NewtonMpc, MpcSolver>(m, "NewtonMpc", "NMPC by the real-time iteration of the Newton solver.")
      .def(py::init<ShootingProblem&, NewtonMpcSettings>(), py::arg("problem"), py::arg("settings") = NewtonMpcSettings{},
           py::keep_alive<1, 2>(), "A real-time iteration on `problem`.")
      .def("initialize",
           [](NewtonMpc& s, double t0, py::handle x0, py::object z0) {
             const VectorX x = vec(x0, "initialize", "x0", s.dimX());
             if (z0.is_none()) {
               return released([&] { return s.initialize(t0, x); });
             }
             const ShootingIterate z = z0.cast<ShootingIterate>();
             return released([&] { return s.initialize(t0, x, z); });
           },
           py::arg("t0"), py::arg("x0"), py::arg("z0") = py::none(), "The offline solve at (t0, x0) from z0 (x0 held if None).")
      .def_property_readonly("solution", [](const NewtonMpc& s) { return ShootingIterate(s.solution()); },
                             "The current iterate (a copy: the solver's own changes at every update).")
      .def("solution_u", [](NewtonMpc& s) { return toArray(s.solutionU()); }, "The solution as the single-shooting U.");

  py::enum_<SolverKind>(m, "SolverKind", "Which MPC solver make_mpc_solver builds (IPOPT: the baseline, not built here).")
      .value("CGMRES", SolverKind::CGmres)
      .value("NEWTON", SolverKind::Newton)
      .value("IPOPT", SolverKind::Ipopt);
  py::class_<MpcSolverSettings>(m, "MpcSolverSettings", "The solver's kind and each solver's settings.")
      .def(py::init<>(), "The defaults (C/GMRES).")
      .def_readwrite("kind", &MpcSolverSettings::kind, "The solver.")
      .def_readwrite("cgmres", &MpcSolverSettings::cgmres, "Used when kind is CGMRES.")
      .def_readwrite("newton", &MpcSolverSettings::newton, "Used when kind is NEWTON.")
      .def_readwrite("threads", &MpcSolverSettings::threads, "The FD multiple-shooting problem's threads (0: all cores).");
  py::class_<MpcSolverStack>(m, "MpcSolverStack", "A solver and what it owns (make_mpc_solver).")
      .def_property_readonly("solver", [](MpcSolverStack& s) { return s.solver.get(); },
                             py::return_value_policy::reference_internal, "The solver (CGmresSolver or NewtonMpc).")
      .def_property_readonly("problem", [](MpcSolverStack& s) { return s.problem.get(); },
                             py::return_value_policy::reference_internal, "The multiple-shooting problem (Newton; else None).");
  m.def("make_mpc_solver",
        [](OcpProblem& ocp, const MpcSolverSettings& settings) { return makeMpcSolver(ocp, settings); },
        py::arg("ocp"), py::arg("settings") = MpcSolverSettings{}, py::keep_alive<0, 1>(),
        "The solver settings.kind for ocp (either formulation); ocp is kept alive with it.");

  py::enum_<ControlStatus>(m, "ControlStatus", "How a control update ended; anything but OK came with the safe torque.")
      .value("OK", ControlStatus::Ok)
      .value("NOT_INITIALIZED", ControlStatus::NotInitialized)
      .value("NON_FINITE_INPUT", ControlStatus::NonFiniteInput)
      .value("SOLVER_FAILURE", ControlStatus::SolverFailure)
      .value("TORQUE_LIMIT", ControlStatus::TorqueLimit);
  py::class_<PyControlOutput>(m, "ControlOutput", "What one control update gives.")
      .def_readonly("torque", &PyControlOutput::torque, "The torque to apply (nv; a copy).")
      .def_readonly("status", &PyControlOutput::status, "The controller's status.")
      .def_readonly("solver_status", &PyControlOutput::solver_status, "The solver's status.")
      .def_readonly("update_ms", &PyControlOutput::update_ms, "The update's wall time, ms.")
      .def_readonly("residual_norm", &PyControlOutput::residual_norm, "The solver's residual at the update's start.")
      .def_readonly("iterations", &PyControlOutput::iterations, "The solver's inner iterations.");
  py::class_<NmpcSettings>(m, "NmpcSettings", "The settings of NmpcController.")
      .def(py::init<>(), "The defaults.")
      .def_readwrite("delay", &NmpcSettings::delay, "The measurement-to-torque latency, s (eq. 34).")
      .def_readwrite("latch_failure", &NmpcSettings::latch_failure, "Keep the safe torque after a failure until reset().")
      .def_property("torque_limit", [](const NmpcSettings& s) { return toArray(s.torque_limit); },
                    [](NmpcSettings& s, py::handle x) { s.torque_limit = vec(x, "NmpcSettings.torque_limit", "value"); },
                    "The bound |tau_k| <= limit_k (empty: the model's efforts).");
  py::class_<NmpcController>(m, "NmpcController",
                             "Measured (q, v) in, torque out; never raises in update(), never NaN, never past the bound.")
      .def(py::init<MpcSolver&, const Model&, NmpcSettings>(), py::arg("solver"), py::arg("model"),
           py::arg("settings") = NmpcSettings{}, py::keep_alive<1, 2>(), py::keep_alive<1, 3>(),
           "A controller around `solver` (CGmresSolver, NewtonMpc), the torque bounded by the model's efforts "
           "unless settings give a bound.")
      .def("initialize",
           [](NmpcController& c, double t0, py::handle q0, py::handle v0, py::handle U0) {
             const VectorX q = vec(q0, "initialize", "q0"), v = vec(v0, "initialize", "v0");
             const VectorX U = U0.is_none() ? VectorX() : vec(U0, "initialize", "U0");
             return released([&] { return c.initialize(t0, q, v, U); });
           },
           py::arg("t0"), py::arg("q0"), py::arg("v0"), py::arg("U0") = py::none(),
           "The solver's offline solve from the single-shooting guess U0 (None: the solver's own guess).")
      .def("update",
           [](NmpcController& c, double t, py::handle q, py::handle v) {
             const VectorX qv = measurement(q, "q"), vv = measurement(v, "v");
             ControlOutput out;
             released([&] { out = c.update(t, qv, vv); });
             return PyControlOutput{toArray(*out.torque), out.status, out.solver_status, out.update_ms, out.residual_norm,
                                    out.gmres_iterations};
           },
           py::arg("t"), py::arg("q"), py::arg("v"),
           "One control update at the measured state: a wrong size or NaN gives a status and the safe torque.")
      .def("set_safe_torque", [](NmpcController& c, py::handle tau) { c.setSafeTorque(vec(tau, "set_safe_torque", "tau")); },
           py::arg("tau"), "The torque output on any failure (default zero).")
      .def_property_readonly("safe_torque", [](const NmpcController& c) { return toArray(c.safeTorque()); }, "The safe torque.")
      .def_property_readonly("torque_limit", [](const NmpcController& c) { return toArray(c.torqueLimit()); }, "The bound.")
      .def_property_readonly("solver", py::overload_cast<>(&NmpcController::solver), py::return_value_policy::reference_internal,
                             "The solver, whichever it is.")
      .def("failed", &NmpcController::failed, "Whether a failure is latched.")
      .def("reset", &NmpcController::reset, "Clears a latched failure.");
}

}  // namespace idmpc::python
