"""Input the library used to accept without a word (issue 32 items 12 to 14): each is now an
idmpc.Error naming what is wrong, or a plant failure with the last finite state."""
import math

import numpy as np
import pytest

import idmpc


def test_spatial_values_are_checked():
    with pytest.raises(idmpc.Error, match="not a rotation"):
        idmpc.SE3(2.0 * np.eye(3))
    with pytest.raises(idmpc.Error, match="not a rotation"):
        idmpc.SE3(np.diag([1.0, 1.0, -1.0]))  # a reflection
    M = idmpc.SE3()
    with pytest.raises(idmpc.Error, match="not a rotation"):
        M.rotation = np.zeros((3, 3))
    with pytest.raises(idmpc.Error, match="zero or not finite"):
        idmpc.SE3.from_quaternion([0.0, 0.0, 0.0, 0.0])
    for mass in (math.nan, -1.0, math.inf):
        with pytest.raises(idmpc.Error, match="mass"):
            idmpc.Inertia.from_mass_com_inertia(mass, np.zeros(3), np.eye(3))
    with pytest.raises(idmpc.Error, match="finite"):
        idmpc.Inertia.from_mass_com_inertia(1.0, [math.nan, 0, 0], np.eye(3))


def test_models_and_weights_are_checked():
    model = idmpc.build_chain(2)
    with pytest.raises(idmpc.Error, match="gravity"):
        model.gravity = [0.0, 0.0, math.nan]
    assert np.all(np.isfinite(model.gravity))
    with pytest.raises(idmpc.Error, match="not finite"):
        idmpc.Weight.diagonal([1.0, math.inf])
    anymal = idmpc.load_model("anymal")
    q = idmpc.neutral_configuration(anymal)
    q[3:7] = 0.0
    with pytest.raises(idmpc.Error, match="quaternion"):
        idmpc.rnea(anymal, idmpc.Data(anymal), q, np.zeros(anymal.nv), np.zeros(anymal.nv))
    with pytest.raises(idmpc.Error, match="zero or not finite"):
        idmpc.normalize_configuration(anymal, q)


def test_solver_settings_and_delays_are_checked():
    arm = idmpc.load_model("arm")
    cost = idmpc.CostSum()
    cost.add("v", idmpc.VariableResidual(idmpc.KnotVariable.VELOCITY, arm.nv), 1.0)
    ocp = idmpc.InverseDynamicsOcp(arm, cost, idmpc.CostSum(), idmpc.InverseDynamicsOcpSettings(N=3))
    with pytest.raises(idmpc.Error, match="divergence_threshold"):
        idmpc.CGmresSolver(ocp, idmpc.CGmresSettings(divergence_threshold=math.nan))
    solver = idmpc.CGmresSolver(ocp)
    x = np.zeros(8)
    for delay in (math.nan, -1.0, 1e6):
        with pytest.raises(idmpc.Error, match="delay"):
            solver.applied_torque(x, delay)


def test_plants_report_a_non_finite_torque_and_refuse_a_huge_step():
    arm = idmpc.build_chain(2)
    sim = idmpc.RigidBodySim(arm, 1e-3)
    sim.reset(np.full(2, 0.3), np.zeros(2))
    sim.step(np.zeros(2), 0.01)
    q = sim.q.copy()
    sim.step(np.full(2, math.nan), 0.01)
    assert "non-finite torque" in sim.failure
    np.testing.assert_array_equal(sim.q, q)
    with pytest.raises(idmpc.Error, match="sub-steps"):
        sim.step(np.zeros(2), 1e9)


def test_plants_saturate_at_an_effort_limit():
    arm = idmpc.build_chain(2)
    sim = idmpc.RigidBodySim(arm, 1e-3)
    sim.set_effort_limit(np.array([1.0, 2.0]))
    sim.reset(np.zeros(2), np.zeros(2))
    sim.step(np.array([5.0, -5.0]), 0.01)
    np.testing.assert_array_equal(sim.applied_torque, [1.0, -2.0])
    with pytest.raises(idmpc.Error, match="entry 0 = -1 must be >= 0"):
        sim.set_effort_limit(np.array([-1.0, 2.0]))


def test_messages_name_the_wrong_argument():
    arm = idmpc.load_model("arm")
    solver = idmpc.CGmresSolver(idmpc.InverseDynamicsOcp(arm, idmpc.CostSum(), idmpc.CostSum(),
                                                         idmpc.InverseDynamicsOcpSettings(N=3)))
    controller = idmpc.NmpcController(solver, arm, idmpc.NmpcSettings())
    with pytest.raises(idmpc.Error, match="entry 2 is nan, not finite"):
        controller.set_safe_torque(np.array([0.0, 0.0, math.nan, 0.0]))
    data = idmpc.Data(arm)
    z = np.zeros(arm.nv)
    with pytest.raises(idmpc.Error, match="'forces' must be a list of FrameForce.*got a int"):
        idmpc.rnea(arm, data, np.zeros(arm.nq), z, z, forces=3, f=np.zeros(3))
    with pytest.raises(idmpc.Error, match=r"'forces'\[1\] is a str, not a FrameForce"):
        idmpc.rnea(arm, data, np.zeros(arm.nq), z, z, forces=[idmpc.FrameForce(arm, 0), "tip"], f=np.zeros(6))
