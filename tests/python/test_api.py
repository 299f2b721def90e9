"""The module's surface: every public name and method is used by some test or example (so that a
binding added without a test fails here), every function and method has a docstring beyond its
signature, the statuses are enums, and the version is the project's."""
import inspect
import pathlib
import re

import idmpc

HERE = pathlib.Path(__file__).resolve().parent
SOURCES = [*HERE.glob("test_*.py"), *(HERE.parents[1] / "examples" / "python").glob("*.py")]
# Inherited from pybind11 or Python itself, not ours to test.
SKIP = {"__init__", "__repr__", "__eq__", "__ne__", "__hash__", "__int__", "__index__", "__getstate__",
        "__setstate__", "__len__", "__add__", "__sub__", "__neg__", "__mul__", "__str__", "__format__", "name", "value"}


def public():
    return {n: getattr(idmpc, n) for n in dir(idmpc) if not n.startswith("_")}


def members(cls):
    for n, value in vars(cls).items():
        if n in SKIP or (n.startswith("_") and n not in ("__len__",)):
            continue
        yield n, value


def test_every_public_name_and_method_is_used_somewhere():
    """Module names as idmpc.<name>, methods as .<name>; the properties are read by the next test."""
    text = "\n".join(p.read_text() for p in SOURCES)
    unused = [n for n in public() if n != "Error" and not re.search(rf"idmpc\.{n}\b", text)]
    for n, obj in public().items():
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            unused += [f"{n}.{m}" for m, value in members(obj) if callable(value) and not isinstance(value, obj)
                       and not re.search(rf"\.{m}\(", text)]  # called, not merely named
    assert not unused, f"bound but never called by a test or example: {unused}"


def test_every_property_of_every_class_reads():
    """An instance of each class with properties, each property read (settings written back)."""
    instances = instances_of_every_class()
    classes = {n for n, obj in public().items() if inspect.isclass(obj) and any(
        isinstance(v, property) for _, v in members(obj)) and not issubclass(obj, BaseException)}
    assert classes <= set(instances), f"no instance for {sorted(classes - set(instances))}"
    for name, instance in instances.items():
        for cls in type(instance).__mro__:
            for m, value in members(cls):
                if isinstance(value, property):
                    current = getattr(instance, m)
                    assert current is not None, f"{name}.{m}"
                    if value.fset is not None and name.endswith("Settings"):
                        setattr(instance, m, current)
                        assert type(getattr(instance, m)) is type(current), f"{name}.{m}"


def knot_point():
    """The KnotPoint a Python constraint is given, caught from inside a residual evaluation."""
    import numpy as np
    seen = []

    class Spy(idmpc.EqualityConstraint):
        def __init__(self):
            super().__init__(1, "spy")

        def value(self, x):
            seen.append(x)
            return [0.0]

        def jacobian(self, x):
            return np.zeros((1, 3 * 2 + x.u.size + x.f.size))

    model = idmpc.build_chain(2)
    ocp = idmpc.InverseDynamicsOcp(model, idmpc.CostSum(), idmpc.CostSum(), idmpc.InverseDynamicsOcpSettings(N=2),
                                   constraints=[Spy()])
    ocp.residual(0.0, np.zeros(4), 0.2, np.zeros(ocp.dim_u))
    assert isinstance(seen[0], idmpc.KnotPoint) and seen[0].q.shape == (2,) and seen[1].t == 0.1
    return seen[0]


def instances_of_every_class():
    import numpy as np
    model = idmpc.load_model("anymal")
    data = idmpc.Data(model)
    arm = idmpc.load_model("arm")
    cost = idmpc.CostSum()
    cost.add("v", idmpc.VariableResidual(idmpc.KnotVariable.VELOCITY, arm.nv), 1.0)
    ocp = idmpc.InverseDynamicsOcp(arm, cost, idmpc.CostSum(), idmpc.InverseDynamicsOcpSettings(N=3))
    fd = idmpc.ForwardDynamicsOcp(arm, cost, idmpc.CostSum(), idmpc.ForwardDynamicsOcpSettings(N=3))
    problem = idmpc.MultipleShootingProblem(ocp)
    x = np.zeros(8)
    z = problem.iterate_at_state(x)
    contacts = [idmpc.Contact("LF_FOOT")]
    anymal_ocp = idmpc.InverseDynamicsOcp(model, idmpc.CostSum(), idmpc.CostSum(),
                                          idmpc.InverseDynamicsOcpSettings(N=2, contacts=contacts))
    newton_mpc = idmpc.NewtonMpc(problem)
    srdf = idmpc.read_srdf(idmpc.model_directory() + "/anymal_c/anymal.srdf")
    robot = idmpc.load_robot_file(idmpc.model_directory() + "/go1/go1.yaml")
    controller = idmpc.NmpcController(idmpc.CGmresSolver(ocp), arm)
    out = controller.update(0.0, x[:4], x[4:])
    assert isinstance(out, idmpc.ControlOutput) and isinstance(newton_mpc, idmpc.MpcSolver)
    assert isinstance(problem, idmpc.ShootingProblem) and isinstance(ocp, idmpc.OcpProblem)
    sim = idmpc.RigidBodySim(arm, 1e-3)
    assert isinstance(sim, idmpc.Plant) and isinstance(anymal_ocp.contact_schedule(), idmpc.ContactSchedule)
    assert isinstance(model.joints[1], idmpc.JointModel) and isinstance(model.frames[0], idmpc.Frame)
    assert isinstance(idmpc.TorqueLimits(arm), idmpc.InequalityConstraint) and isinstance(cost, idmpc.CostSum)
    assert isinstance(ocp.layout, idmpc.StageLayout) and isinstance(z, idmpc.ShootingIterate)
    assert isinstance(ocp.residual_norms(np.zeros(ocp.dim_u)), idmpc.ResidualNorms)
    assert isinstance(problem.evaluate(0.0, x, 0.1, z), idmpc.ShootingEvaluation)
    assert isinstance(idmpc.VariableResidual(idmpc.KnotVariable.FORCE, 3), idmpc.Residual)
    assert model.frames[0].kind in idmpc.FrameKind.__members__.values()
    assert model.joints[1].kind == idmpc.JointKind.FREE_FLYER and model.joints[2].kind == idmpc.JointKind.REVOLUTE
    assert idmpc.DerivativeMode.FULL_MATRIX != idmpc.InverseDynamicsOcpSettings().derivatives
    assert idmpc.NewtonSettings().hessian == idmpc.HessianMode.GAUSS_NEWTON
    assert idmpc.CGmresSettings().orthogonalization == idmpc.Orthogonalization.MODIFIED
    assert idmpc.HorizonLaw(Tf=2.0, alpha=0.0).at(5.0) == 2.0
    assert idmpc.LimitRange.SOFT != idmpc.LimitRange.HARD
    out = {
        "Model": model, "Data": data, "JointModel": model.joints[1], "Frame": model.frames[0],
        "FrameForce": idmpc.FrameForce(model, "LF_FOOT"), "Motion": idmpc.Motion(), "Force": idmpc.Force(),
        "SE3": idmpc.SE3(), "Inertia": idmpc.Inertia(), "Reference": idmpc.Reference([1.0]),
        "Weight": idmpc.Weight.diagonal([1.0]), "Residual": idmpc.FrameVelocityResidual(model, "LF_FOOT"),
        "Contact": contacts[0], "Baumgarte": idmpc.Baumgarte(), "ContactSchedule": anymal_ocp.contact_schedule(),
        "InequalityConstraint": idmpc.FrictionCone(contacts, "LF_FOOT", 0.5), "RelaxedBarrier": idmpc.RelaxedBarrier(),
        "StageLayout": ocp.layout, "ResidualNorms": ocp.residual_norms(np.zeros(ocp.dim_u)),
        "OcpProblem": ocp, "InverseDynamicsOcpSettings": idmpc.InverseDynamicsOcpSettings(),
        "InverseDynamicsOcp": ocp, "ForwardDynamicsOcpSettings": idmpc.ForwardDynamicsOcpSettings(),
        "ForwardDynamicsOcp": fd, "ShootingIterate": z, "ShootingEvaluation": problem.evaluate(0.0, x, 0.1, z),
        "ShootingProblem": problem, "MultipleShootingProblem": problem,
        "ForwardDynamicsShootingProblem": idmpc.ForwardDynamicsShootingProblem(fd),
        "MpcSolver": newton_mpc, "HorizonLaw": idmpc.HorizonLaw(), "MpcSolverSettings": idmpc.MpcSolverSettings(),
        "MpcSolverStack": idmpc.make_mpc_solver(ocp, idmpc.MpcSolverSettings(kind=idmpc.SolverKind.NEWTON)), "CGmresSettings": idmpc.CGmresSettings(), "CGmresSolver": idmpc.CGmresSolver(ocp),
        "NewtonSettings": idmpc.NewtonSettings(), "NewtonSolver": idmpc.NewtonSolver(problem),
        "NewtonMpcSettings": idmpc.NewtonMpcSettings(), "NewtonMpc": newton_mpc, "ControlOutput": out,
        "NmpcSettings": idmpc.NmpcSettings(), "NmpcController": controller,
        "ExternalWrench": idmpc.ExternalWrench("link1"), "Plant": sim, "RigidBodySim": sim,
        "ConfigurationResidual": idmpc.ConfigurationResidual(arm, np.zeros(4)),
        "FramePlacementResidual": idmpc.FramePlacementResidual(arm, "tip", idmpc.SE3()),
        "FrameTranslationResidual": idmpc.FrameTranslationResidual(arm, "tip", np.zeros(3)),
        "FrameVelocityResidual": idmpc.FrameVelocityResidual(arm, "tip"),
        "CenterOfMassResidual": idmpc.CenterOfMassResidual(arm, np.zeros(3)),
        "VariableResidual": idmpc.VariableResidual(idmpc.KnotVariable.TORQUE, 4),
        "JointPositionLimits": idmpc.JointPositionLimits(model, idmpc.LimitRange.SOFT),
        "JointVelocityLimits": idmpc.JointVelocityLimits(model), "TorqueLimits": idmpc.TorqueLimits(model),
        "UnilateralContactForce": idmpc.UnilateralContactForce(contacts, "LF_FOOT"),
        "FrictionCone": idmpc.FrictionCone(contacts, "LF_FOOT", 0.5),
        "EqualityConstraint": idmpc.EqualityConstraint(2), "KnotPoint": knot_point(),
        "Srdf": srdf, "SrdfGroupState": srdf.group_states[0], "RobotDescription": robot, "RobotFoot": robot.feet[0],
    }
    if hasattr(idmpc, "MujocoSim"):
        out["MujocoSim"] = idmpc.MujocoSim(arm, idmpc.model_directory() + "/arm/arm.xml")
    return out


def test_every_function_and_method_has_a_docstring():
    missing = []
    for n, obj in public().items():
        if inspect.isclass(obj):
            if not (obj.__doc__ or "").strip():
                missing.append(n)
            for m, value in members(obj):
                doc = getattr(value, "__doc__", "") or ""
                if callable(value) or isinstance(value, (property, staticmethod)):
                    # pybind11 starts a docstring with the signature; ours follows it.
                    body = [line for line in doc.splitlines() if line.strip() and not line.startswith(f"{m}(")
                            and not re.match(r"^\d+\. ", line) and "Overloaded function" not in line]
                    if isinstance(value, property):
                        body = [line for line in doc.splitlines() if line.strip()]
                    if not body:
                        missing.append(f"{n}.{m}")
        elif callable(obj):
            body = [line for line in (obj.__doc__ or "").splitlines() if line.strip() and not line.startswith(f"{n}(")]
            if not body:
                missing.append(n)
    assert not missing, f"no docstring: {missing}"


def test_statuses_are_enums_and_the_version_is_the_projects(root):
    assert {s.name for s in idmpc.SolverStatus.__members__.values()} == {
        "OK", "NOT_INITIALIZED", "NOT_CONVERGED", "NON_FINITE", "DIVERGED"}
    assert idmpc.ControlStatus.TORQUE_LIMIT.name == "TORQUE_LIMIT" and int(idmpc.ControlStatus.OK) == 0
    assert issubclass(idmpc.Error, ValueError)
    version = re.search(r"project\(idmpc VERSION ([0-9.]+)", (root / "CMakeLists.txt").read_text()).group(1)
    assert idmpc.__version__ == version
    for enum in (idmpc.JointKind, idmpc.FrameKind, idmpc.ReferenceFrame, idmpc.ContactType, idmpc.DerivativeMode,
                 idmpc.HessianMode, idmpc.Orthogonalization, idmpc.LimitRange, idmpc.FrictionConeForm,
                 idmpc.ConfigurationError, idmpc.KnotVariable):
        assert len(enum.__members__) >= 2 and enum.__doc__
