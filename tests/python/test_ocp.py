"""The stage model and the problems from Python: the gradient test of the optimality conditions
(docs/optimality_conditions.md) on both formulations, the contact schedule, the inequality
terms and the references, weights and spatial types they are built from."""
import gc

import numpy as np
import pytest

import idmpc

FEET = ["LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"]


def anymal_ocp(inequalities=False, N=4):
    model = idmpc.load_model("anymal")
    q0 = idmpc.neutral_configuration(model)
    q0[2] = 0.5
    data = idmpc.Data(model)
    idmpc.forward_kinematics(model, data, q0)
    contacts = [idmpc.Contact(f, p_ref=idmpc.frame_placement(model, data, f).translation) for f in FEET]
    stage, terminal = idmpc.CostSum(), idmpc.CostSum()
    configuration = idmpc.ConfigurationResidual(model, q0, idmpc.ConfigurationError.TANGENT)
    stage.add("configuration", configuration, 10.0)
    stage.add("velocity", idmpc.VariableResidual(idmpc.KnotVariable.VELOCITY, model.nv), 1.0)
    stage.add("acceleration", idmpc.VariableResidual(idmpc.KnotVariable.ACCELERATION, model.nv), 1e-3)
    stage.add("torque", idmpc.VariableResidual(idmpc.KnotVariable.TORQUE, model.nv), 1e-4)
    stage.add("force", idmpc.VariableResidual(idmpc.KnotVariable.FORCE, 12, np.tile([0, 0, 100.0], 4)), 1e-4)
    stage.add("com", idmpc.CenterOfMassResidual(model, [0.0, 0.0, 0.45]), 1.0)
    stage.add("foot velocity", idmpc.FrameVelocityResidual(model, "LF_FOOT"), 0.1)
    stage.add("foot", idmpc.FrameTranslationResidual(model, "LF_FOOT", contacts[0].p_ref), 1.0)
    stage.add("base", idmpc.FramePlacementResidual(model, "base", idmpc.SE3([[1, 0, 0], [0, 1, 0], [0, 0, 1.0]], [0, 0, 0.5])), 1.0)
    terminal.add("configuration", configuration, 10.0)
    terms = []
    if inequalities:
        terms = [idmpc.TorqueLimits(model, 40.0), idmpc.JointVelocityLimits(model), idmpc.JointPositionLimits(model)]
        terms += [idmpc.FrictionCone(contacts, f, 0.6) for f in FEET] + [idmpc.UnilateralContactForce(contacts, "LF_FOOT")]
        terms.append(idmpc.FrictionCone(contacts, "RH_FOOT", 0.6, idmpc.FrictionConeForm.SMOOTH, eps=1e-2))
    settings = idmpc.InverseDynamicsOcpSettings(N=N, contacts=contacts, baumgarte=idmpc.Baumgarte(k_v=20.0, k_q=100.0),
                                                barrier=idmpc.RelaxedBarrier(weight=0.05, delta=2.0))
    ocp = idmpc.InverseDynamicsOcp(model, stage, terminal, settings, terms)
    v0 = 0.1 * np.sin(np.arange(model.nv))
    return model, ocp, np.concatenate([q0, v0])


def test_affine_inequality_rows():
    """The rows the Newton solver keeps feasible: all but the ID torque limits' and the smooth cone's."""
    model, ocp, _ = anymal_ocp(inequalities=True)
    problem = idmpc.MultipleShootingProblem(ocp)
    torque, velocity, position = idmpc.TorqueLimits(model, 40.0), idmpc.JointVelocityLimits(model), idmpc.JointPositionLimits(model)
    assert torque.affine and velocity.affine and position.affine  # in z; the ID stage condenses u = ID(...)
    expected = [False] * torque.dim + [True] * (velocity.dim + position.dim)
    expected += [True] * (4 * 4 + 1) + [False]  # four pyramids, a unilateral force, the smooth cone
    assert problem.affine_inequalities == expected


def gradient_test(ocp, x, U, indices, horizon, t=0.1):
    """Rows of F = (1 / dtau) d(augmented cost) / dU, by central differences."""
    F = ocp.residual(t, x, horizon, U)
    dtau = horizon / ocp.N
    for k in indices:
        e = np.zeros_like(U)
        e[k] = 1e-6
        fd = (ocp.augmented_cost(t, x, horizon, U + e) - ocp.augmented_cost(t, x, horizon, U - e)) / 2e-6
        assert fd / dtau == pytest.approx(F[k], rel=1e-5, abs=1e-5), k


@pytest.mark.parametrize("inequalities", [False, True])
def test_inverse_dynamics_gradient_test(inequalities):
    model, ocp, x = anymal_ocp(inequalities)
    U = np.zeros(ocp.dim_u)
    for i in range(ocp.N):
        U[ocp.block(i, "f")] = np.tile([0.0, 0.0, 90.0], 4) + np.sin(np.arange(12) + i)
        U[ocp.block(i, "a")] = 0.1 * np.cos(np.arange(model.nv) * (i + 1))
    layout = ocp.layout
    assert layout.na == model.nv and layout.nf == 12 and layout.neta == 12 and layout.size == U.size // ocp.N
    indices = [ocp.block(i, "a").start + j for i in (0, ocp.N - 1) for j in (0, 5, 17)]
    indices += [ocp.block(i, "f", "RH_FOOT").start + j for i in (1, 2) for j in range(3)]
    gradient_test(ocp, x, U, indices, horizon=0.2)
    norms = ocp.residual_norms(ocp.residual(0.1, x, 0.2, U))
    assert norms.total >= max(norms.baumgarte, norms.without_baumgarte, norms.passive) > 0
    assert ocp.q(0).shape == (model.nq,) and ocp.v(ocp.N).shape == (model.nv,) and ocp.u(0).shape == (model.nv,)
    assert ocp.contact_error(0).shape == (12,) and ocp.max_contact_error() >= 0
    torque = ocp.torque(x[:model.nq], x[model.nq:], U)
    np.testing.assert_allclose(torque, ocp.u(0), atol=1e-9)
    applied = ocp.applied_torque(x, U)
    assert np.all(applied[:6] == 0) and np.allclose(applied[6:], torque[6:])
    assert ocp.predict_state(x, U, 0.0).shape == x.shape and ocp.threads == 1 and ocp.dim_x == x.size


def test_contact_schedule_and_disturbance():
    model, ocp, x = anymal_ocp(N=3)
    s = ocp.contact_schedule()
    assert (s.num_stages, s.num_contacts, s.dim) == (3, 4, 12) and s.index("RF_FOOT") == 2 and s.offset("LH_FOOT") == 3
    assert s.contact(1).frame == "LH_FOOT" and s.num_active(0) == 4
    s.set_active(None, "LF_FOOT", False)
    s.set_active(2, 1, False)
    assert not s.active(0, "LF_FOOT") and not s.active(2, "LH_FOOT") and s.active(1, "LH_FOOT") and s.num_active(2) == 2
    s.set_point_reference(1, "RF_FOOT", [0.3, -0.2, 0.0])
    np.testing.assert_array_equal(s.point_reference(1, "RF_FOOT"), [0.3, -0.2, 0.0])
    s.set_point_reference(None, "RH_FOOT", [0.1, 0.1, 0.0])
    np.testing.assert_array_equal(s.point_reference(2, 3), [0.1, 0.1, 0.0])
    assert isinstance(s.surface_reference(0, 0), idmpc.SE3)
    with pytest.raises(idmpc.Error, match="not a surface contact"):
        s.set_surface_reference(None, 0, idmpc.SE3())
    with pytest.raises(idmpc.Error, match="stage 7"):
        s.set_active(7, 0, True)
    U = np.linspace(-1.0, 1.0, ocp.dim_u)
    F = ocp.residual(0.0, x, 0.3, U)
    for i in range(3):  # an inactive contact's rows pin its force to zero: F = f
        block = ocp.block(i, "f", "LF_FOOT")
        np.testing.assert_array_equal(F[block], U[block])
    ocp.set_disturbance(np.ones(model.nv))
    np.testing.assert_array_equal(ocp.disturbance(), np.ones(model.nv))
    assert not np.allclose(ocp.residual(0.0, x, 0.3, U), F)
    with pytest.raises(idmpc.Error, match="unknown block"):
        ocp.block(0, "b")


def test_forward_dynamics_gradient_test():
    model = idmpc.build_chain(3, 1)
    stage, terminal = idmpc.CostSum(), idmpc.CostSum()
    stage.add("q", idmpc.ConfigurationResidual(model, np.zeros(3)), 1.0)
    stage.add("u", idmpc.VariableResidual(idmpc.KnotVariable.TORQUE, model.nactuated), 1e-2)
    stage.add("a", idmpc.VariableResidual(idmpc.KnotVariable.ACCELERATION, model.nv), 1e-3)
    terminal.add("q", idmpc.ConfigurationResidual(model, np.zeros(3)), 1.0)
    settings = idmpc.ForwardDynamicsOcpSettings(N=6, acceleration_weight=idmpc.Weight.diagonal([0.01, 0.01, 0.01]))
    ocp = idmpc.ForwardDynamicsOcp(model, stage, terminal, settings, [idmpc.TorqueLimits(model, 5.0)])
    assert (ocp.N, ocp.nu, ocp.stage_size) == (6, 2, 2)
    x = np.array([0.3, -0.2, 0.1, 0.0, 0.5, -0.5])
    U = np.sin(np.arange(ocp.dim_u))
    gradient_test(ocp, x, U, range(ocp.dim_u), horizon=0.3)
    np.testing.assert_array_equal(ocp.torque(U)[:2], U[ocp.block(0, "u")])
    assert ocp.a(0).shape == (3,) and ocp.q(6).shape == (3,) and ocp.v(6).shape == (3,)


def test_references_weights_residuals_and_spatial_types():
    r = idmpc.Reference.trajectory([0.0, 1.0], np.array([[0.0, 2.0], [1.0, 1.0]]))
    np.testing.assert_allclose(r.evaluate(0.25), [0.5, 1.0])
    assert r.size == 2 and r.is_time_varying()
    f = idmpc.Reference.function(3, lambda t: [t, 2 * t, 3 * t])
    np.testing.assert_allclose(f.evaluate(2.0), [2.0, 4.0, 6.0])
    with pytest.raises(idmpc.Error, match="value returned"):
        idmpc.Reference.function(2, lambda t: [t]).evaluate(0.0)
    with pytest.raises(idmpc.Error, match="raised"):
        idmpc.Reference.function(2, lambda t: 1 / 0).evaluate(0.0)
    c = idmpc.Reference.constant([1.0, 2.0])
    assert not c.is_time_varying() and idmpc.Reference([3.0]).size == 1
    assert idmpc.Weight.full(np.eye(3)).size == 3 and idmpc.Weight.diagonal([1.0, 2.0]).size == 2
    with pytest.raises(idmpc.Error):
        idmpc.Weight.diagonal([-1.0])
    model = idmpc.load_model("arm")
    for residual, dim in [(idmpc.ConfigurationResidual(model, np.zeros(4)), 4),
                          (idmpc.FrameTranslationResidual(model, "tip", [0, 0, 4.0]), 3),
                          (idmpc.FramePlacementResidual(model, "tip", idmpc.Reference(idmpc.placement_to_vector(idmpc.SE3()))), 6),
                          (idmpc.FrameVelocityResidual(model, "tip"), 6), (idmpc.CenterOfMassResidual(model, [0, 0, 2.0]), 3)]:
        assert residual.dim == dim and residual.describe()
    M = idmpc.SE3.from_quaternion([0.0, 0.0, np.sin(0.3), np.cos(0.3)], [1.0, 2.0, 3.0])
    assert (M * M.inverse()).is_approx(idmpc.SE3.identity())
    np.testing.assert_allclose(idmpc.placement_from_vector(idmpc.placement_to_vector(M)).homogeneous(), M.homogeneous())
    np.testing.assert_allclose(M.quaternion(), [0.0, 0.0, np.sin(0.3), np.cos(0.3)])
    np.testing.assert_allclose(M.act_inv_point(M.act_point([1.0, 0.0, 0.0])), [1.0, 0.0, 0.0], atol=1e-15)
    nu = np.array([0.1, -0.2, 0.3, 0.4, -0.1, 0.2])
    np.testing.assert_allclose(idmpc.log6(idmpc.exp6(nu)), nu, atol=1e-14)
    np.testing.assert_allclose(idmpc.log3(idmpc.exp3(nu[3:])), nu[3:], atol=1e-14)
    np.testing.assert_allclose(idmpc.jexp3(nu[3:]) @ idmpc.jlog3(nu[3:]), np.eye(3), atol=1e-12)
    np.testing.assert_allclose(idmpc.jexp6(nu) @ idmpc.jlog6(nu), np.eye(6), atol=1e-12)
    m = idmpc.Motion([1.0, 0, 0], [0, 0, 1.0])
    np.testing.assert_allclose(M.act(m).vector(), M.action_matrix() @ m.vector())
    np.testing.assert_allclose(M.act_inv(M.act(m)).vector(), m.vector(), atol=1e-14)
    force = idmpc.Force.from_vector(np.arange(6.0))
    np.testing.assert_allclose(M.act(force).vector(), M.dual_action_matrix() @ force.vector())
    np.testing.assert_allclose(M.act_inv(M.act(force)).vector(), force.vector(), atol=1e-13)
    assert force.dot(m) == pytest.approx(0 * 1 + 5 * 1)
    np.testing.assert_allclose((m + m - m).vector(), m.vector())
    np.testing.assert_allclose((-m * 2.0).vector(), -2 * m.vector())
    np.testing.assert_allclose(m.cross(m).vector(), 0.0)
    np.testing.assert_allclose((force + force - force * 2.0 - (-force)).vector(), force.vector())
    assert idmpc.Motion.from_vector(nu).linear.shape == (3,) and idmpc.Force().angular.shape == (3,)
    Y = idmpc.Inertia.from_mass_com_inertia(2.0, [0.1, 0.0, 0.0], np.eye(3))
    np.testing.assert_allclose((Y * m).vector(), Y.matrix() @ m.vector())
    np.testing.assert_allclose(Y.com, [0.1, 0, 0]) and np.testing.assert_allclose(Y.inertia_about_com(), np.eye(3), atol=1e-15)
    assert (Y + Y).mass == 4.0 and Y.transformed_by(idmpc.SE3()).mass == 2.0 and idmpc.Inertia().mass == 0.0


def test_a_failing_python_reference_raises_from_every_thread():
    """A reference function that raises (or returns the wrong shape) inside a solver call, on
    the caller's or a worker thread of the stage loop, is raised as idmpc.Error when the call
    returns; the library itself saw NaN (docs/python.md)."""
    model = idmpc.build_chain(3)
    calls = []

    def reference(t):
        calls.append(t)
        if t > 0.05:
            raise RuntimeError("the reference broke at t = %.2f" % t)
        return np.zeros(3)

    stage = idmpc.CostSum()
    stage.add("q", idmpc.ConfigurationResidual(model, idmpc.Reference.function(3, reference)), 1.0)
    for threads in (1, 2):
        ocp = idmpc.InverseDynamicsOcp(model, stage, idmpc.CostSum(), idmpc.InverseDynamicsOcpSettings(N=8, threads=threads))
        x, U = np.zeros(6), np.zeros(ocp.dim_u)
        ocp.residual(0.0, x, 0.04, U)  # every stage before t = 0.05: fine
        with pytest.raises(idmpc.Error, match="the reference broke"):
            ocp.residual(0.0, x, 0.4, U)
        with pytest.raises(idmpc.Error, match="the reference broke"):
            ocp.augmented_cost(0.0, x, 0.4, U)
        np.testing.assert_array_equal(ocp.residual(0.0, x, 0.04, U).shape, (ocp.dim_u,))  # and it recovers
    solver = idmpc.CGmresSolver(ocp, idmpc.CGmresSettings(horizon=idmpc.HorizonLaw(Tf=0.4, alpha=0.0)))
    controller = idmpc.NmpcController(solver, model)
    with pytest.raises(idmpc.Error, match="the reference broke"):
        controller.initialize(0.0, np.zeros(3), np.zeros(3))
    assert len(calls) > 0


class ElbowBelow(idmpc.InequalityConstraint):
    """g = 0.4 - q_2 >= 0: a joint limit written in Python."""

    def __init__(self, nv):
        super().__init__(1, "elbow below 0.4 rad", affine=True, support=[1])
        self.nv = nv

    def value(self, x):
        return [0.4 - x.q[1]]

    def jacobian(self, x):
        J = np.zeros((1, 3 * self.nv + x.u.size + x.f.size))
        J[0, 1] = -1.0  # d/d(dq_2)
        return J


class AccelerationsSum(idmpc.EqualityConstraint):
    """C = a_1 + a_2 = 0: an equality over the stage's variables, in Python."""

    def __init__(self, nv):
        super().__init__(1, "a_1 + a_2 = 0")
        self.nv = nv

    def value(self, x):
        return [x.a[0] + x.a[1]]

    def jacobian(self, x):
        J = np.zeros((1, 3 * self.nv + x.u.size + x.f.size))
        J[0, 2 * self.nv:2 * self.nv + 2] = 1.0
        return J


def test_constraints_written_in_python():
    model = idmpc.build_chain(3)
    stage, terminal = idmpc.CostSum(), idmpc.CostSum()
    q_ref = np.array([0.0, 1.0, 0.0])  # pulls the elbow past its Python limit
    stage.add("q", idmpc.ConfigurationResidual(model, q_ref), 10.0)
    stage.add("a", idmpc.VariableResidual(idmpc.KnotVariable.ACCELERATION, 3), 1e-3)
    stage.add("u", idmpc.VariableResidual(idmpc.KnotVariable.TORQUE, 3), 1e-4)
    terminal.add("q", idmpc.ConfigurationResidual(model, q_ref), 10.0)
    limit, equality = ElbowBelow(model.nv), AccelerationsSum(model.nv)
    assert limit.dim == 1 and limit.describe() == "elbow below 0.4 rad" and equality.dim == 1
    inequalities, constraints = [limit], [equality]
    ocp = idmpc.InverseDynamicsOcp(model, stage, terminal, idmpc.InverseDynamicsOcpSettings(N=10), inequalities, constraints)
    del limit, equality
    inequalities.clear(), constraints.clear()  # the problem holds its Python terms itself
    gc.collect()
    assert ocp.layout.nmu == 1
    x = np.array([0.1, 0.2, -0.1, 0.0, 0.3, 0.0])
    U = 0.1 * np.sin(np.arange(ocp.dim_u))
    gradient_test(ocp, x, U, [ocp.block(i, "a").start + j for i in (0, 5) for j in range(3)], horizon=0.5)
    F = ocp.residual(0.1, x, 0.5, U)
    np.testing.assert_allclose(F[ocp.block(3, "mu")], U[ocp.block(3, "a")][:2].sum(), atol=1e-14)  # row (22): C
    problem = idmpc.MultipleShootingProblem(ocp)
    assert problem.affine_inequalities == [True]  # declared so, and it reads dq_2 alone
    unsupported = idmpc.InequalityConstraint(1, "reads all of z", affine=True)
    reads_u = idmpc.InverseDynamicsOcp(model, stage, terminal, idmpc.InverseDynamicsOcpSettings(N=10), [unsupported])
    assert idmpc.MultipleShootingProblem(reads_u).affine_inequalities == [False]  # u = ID(...) is condensed
    z = problem.iterate_at_state(x)
    status = idmpc.NewtonSolver(problem, idmpc.NewtonSettings(kkt_tolerance=1e-7)).solve(0.0, x, 1.0, z)
    assert status == idmpc.SolverStatus.OK
    elbow = [q[1] for q in z.q[:-1]]  # the stages' knots (the terminal knot has no inequality terms)
    assert max(elbow) <= 0.4 + 1e-6 and max(elbow) > 0.39  # pushed onto the limit
    assert max(abs(a[0] + a[1]) for a in z.a) < 1e-7

    class Broken(ElbowBelow):
        def jacobian(self, x):
            raise ValueError("no Jacobian today")

    for threads in (1, 2):
        broken = idmpc.InverseDynamicsOcp(model, stage, terminal, idmpc.InverseDynamicsOcpSettings(N=10, threads=threads),
                                          [Broken(model.nv)])
        with pytest.raises(idmpc.Error, match="no Jacobian today"):
            idmpc.NewtonSolver(idmpc.MultipleShootingProblem(broken)).solve(0.0, x, 1.0, problem.iterate_at_state(x))
    with pytest.raises(idmpc.Error, match="dim must be >= 1"):
        idmpc.InequalityConstraint(0)
    with pytest.raises(idmpc.Error, match="support names column 1 twice"):
        idmpc.InequalityConstraint(1, support=[1, 1])
    with pytest.raises(idmpc.Error, match="negative"):
        idmpc.InequalityConstraint(1, support=[-2])
