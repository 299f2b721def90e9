"""Frame kinematics, their derivatives and the configuration maps from Python, against finite
differences in numpy, and a model built body by body against the same model from its URDF."""
import numpy as np
import pytest

import idmpc

EPS = 1e-6


@pytest.fixture(scope="module")
def anymal():
    model = idmpc.load_model("anymal")
    rng = np.random.default_rng(5)
    q = idmpc.random_configuration(model, seed=5)
    return model, idmpc.Data(model), q, rng.standard_normal(model.nv), rng.standard_normal(model.nv)


def tangent_fd(model, fn, q):
    return np.column_stack([(fn(idmpc.integrate(model, q, EPS * e)) - fn(idmpc.integrate(model, q, -EPS * e))) / (2 * EPS)
                            for e in np.eye(model.nv)])


def test_point_frame_derivatives(anymal):
    model, data, q, v, a = anymal
    foot = model.frame_index("RH_FOOT")

    def point(qq, vv, aa, which):
        idmpc.compute_kinematics_world(model, data, qq, vv, aa)
        return [idmpc.frame_point_position, idmpc.frame_point_velocity, idmpc.frame_point_acceleration][which](model, data, foot)

    idmpc.compute_kinematics_world(model, data, q, v, a)
    dp, dpdot, dpddot_dq, dpddot_dv = idmpc.frame_point_derivatives(model, data, foot)
    for analytical, which in [(dp, 0), (dpdot, 1), (dpddot_dq, 2)]:
        np.testing.assert_allclose(analytical, tangent_fd(model, lambda x: point(x, v, a, which), q), atol=1e-6)
    fd_v = np.column_stack([(point(q, v + EPS * e, a, 2) - point(q, v - EPS * e, a, 2)) / (2 * EPS) for e in np.eye(model.nv)])
    np.testing.assert_allclose(dpddot_dv, fd_v, atol=1e-6)
    # The same quantities by the body-frame functions.
    p, pdot, pddot = (point(q, v, a, k) for k in range(3))
    idmpc.forward_kinematics(model, data, q, v, a)
    classical = idmpc.frame_classical_acceleration(model, data, foot, idmpc.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    np.testing.assert_allclose(classical.linear, pddot, atol=1e-10)
    velocity = idmpc.frame_velocity(model, data, foot, idmpc.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    np.testing.assert_allclose(velocity.linear, pdot, atol=1e-12)
    idmpc.forward_kinematics(model, data, q)
    idmpc.update_frame_placements(model, data)
    np.testing.assert_allclose(data.oMf[foot].translation, p, atol=1e-12)


def test_surface_frame_derivatives_and_jacobians(anymal):
    model, data, q, v, a = anymal
    frame = model.frame_index("LF_FOOT")

    def surface(qq, vv, aa):
        idmpc.compute_kinematics_world(model, data, qq, vv, aa)
        return np.concatenate([idmpc.frame_surface_velocity(model, data, frame).vector(),
                               idmpc.frame_surface_acceleration(model, data, frame).vector()])

    idmpc.compute_kinematics_world(model, data, q, v, a)
    dV_dq, dV_dv, dA_dq, dA_dv = idmpc.frame_surface_derivatives(model, data, frame)
    np.testing.assert_allclose(np.vstack([dV_dq, dA_dq]), tangent_fd(model, lambda x: surface(x, v, a), q), atol=1e-6)
    fd_v = np.column_stack([(surface(q, v + EPS * e, a) - surface(q, v - EPS * e, a)) / (2 * EPS) for e in np.eye(model.nv)])
    np.testing.assert_allclose(np.vstack([dV_dv, dA_dv]), fd_v, atol=1e-6)
    idmpc.compute_joint_jacobians(model, data, q)
    J_local = idmpc.get_frame_jacobian(model, data, frame, idmpc.ReferenceFrame.LOCAL)
    np.testing.assert_allclose(J_local, dV_dv, atol=1e-12)  # dV/dv is the local frame Jacobian
    idmpc.forward_kinematics(model, data, q, v, a)
    np.testing.assert_allclose(idmpc.frame_velocity(model, data, frame).vector(), J_local @ v, atol=1e-12)
    local_a = idmpc.frame_acceleration(model, data, frame, idmpc.ReferenceFrame.LOCAL).vector()
    np.testing.assert_allclose(local_a, surface(q, v, a)[6:], atol=1e-10)
    assert data.J.shape == (6, model.nv) and len(data.oMi) == model.nbodies and len(data.liMi) == model.nbodies
    assert len(data.v) == len(data.a) == model.nbodies


def test_configuration_maps_and_the_mass_matrix_functions(anymal):
    model, data, q, v, a = anymal
    q_unnormalized = q.copy()
    q_unnormalized[3:7] *= 2.0
    np.testing.assert_allclose(idmpc.normalize_configuration(model, q_unnormalized), q, atol=1e-15)
    end = idmpc.integrate(model, q, v)  # tangent increments are measured at q (+) v
    plus = lambda x: idmpc.difference(model, end, idmpc.integrate(model, x, v))  # noqa: E731
    np.testing.assert_allclose(idmpc.d_integrate_dq(model, q, v), tangent_fd(model, plus, q), atol=1e-6)
    by_v = np.column_stack([(idmpc.difference(model, end, idmpc.integrate(model, q, v + EPS * e))
                             - idmpc.difference(model, end, idmpc.integrate(model, q, v - EPS * e))) / (2 * EPS) for e in np.eye(model.nv)])
    np.testing.assert_allclose(idmpc.d_integrate_dv(model, q, v), by_v, atol=1e-6)
    q1 = idmpc.integrate(model, q, 0.3 * v)
    np.testing.assert_allclose(idmpc.d_difference_dq0(model, q, q1), tangent_fd(model, lambda x: idmpc.difference(model, x, q1), q), atol=1e-6)
    np.testing.assert_allclose(idmpc.d_difference_dq1(model, q, q1), tangent_fd(model, lambda x: idmpc.difference(model, q, x), q1), atol=1e-6)
    w = np.sin(np.arange(model.nv))
    np.testing.assert_allclose(idmpc.minv_times(model, data, q, w), np.linalg.solve(idmpc.crba(model, data, q), w), atol=1e-9)
    dtau_dq, dtau_dv, M = idmpc.compute_rnea_derivatives(model, data, q, v, a)
    for vjp, matrix in zip(idmpc.rnea_vjp(model, data, q, v, a, w), (dtau_dq, dtau_dv, M)):
        np.testing.assert_allclose(vjp, w @ matrix, atol=1e-9)
    assert data.M.shape == data.Minv.shape == data.dtau_dq.shape == data.dtau_dv.shape == data.ddq_dq.shape == data.ddq_dv.shape


URDF = """<robot name="two">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 0.5"/><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0 0 0.5"/><mass value="2"/><inertia ixx="0.2" iyy="0.2" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="5" effort="30"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 1"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="5" effort="30"/></joint>
</robot>"""


def test_a_model_built_body_by_body_equals_its_urdf():
    urdf = idmpc.load_urdf_from_string(URDF, passive_joints=["j2"])
    model = idmpc.Model()
    for parent, mass, name, z in [(0, 1.0, "1", 0.0), (1, 2.0, "2", 1.0)]:
        inertia = idmpc.Inertia.from_mass_com_inertia(mass, [0, 0, 0.5], np.diag([0.1, 0.1, 0.01]) * mass)
        model.add_body(parent, idmpc.JointKind.REVOLUTE, [0, 1, 0], idmpc.SE3(np.eye(3), [0, 0, z]), inertia, "j" + name, "l" + name)
        model.set_limits("j" + name, -2.0, 2.0, 5.0, 30.0)
    model.set_soft_limits("j1", -1.0, 1.0)
    model.set_passive("j2")
    model.add_frame(idmpc.Frame("tip", 2, idmpc.SE3(np.eye(3), [0, 0, 1.0])))
    assert model.has_frame("tip") and model.frame_index("tip") == len(model.frames) - 1 and not model.has_frame("x")
    assert model.has_joint("j2") and model.joint_index("j2") == 2 and model.parents[1:] == [0, 1]
    assert model.passive_dofs == [1] and model.actuated_dofs == [0] and model.total_mass() == pytest.approx(3.0)
    assert model.joint_names[1:] == ["j1", "j2"] and model.body_names[1:] == ["l1", "l2"] and model.nbodies == 3
    assert not model.has_free_flyer_root() and model.joints[2].idx_q == 1 and model.joints[2].idx_v == 1
    np.testing.assert_allclose(model.joints[1].axis, [0, 1, 0])
    np.testing.assert_allclose(model.joint_placements[2].translation, [0, 0, 1.0])
    assert model.inertias[2].mass == 2.0 and model.frames[-1].placement.translation[2] == 1.0
    np.testing.assert_array_equal(model.lower_position_limit, [-2, -2]) and np.testing.assert_array_equal(model.upper_position_limit, [2, 2])
    np.testing.assert_array_equal(model.velocity_limit, [5, 5]) and np.testing.assert_array_equal(model.effort_limit, [30, 30])
    model.gravity = [0, 0, -9.81]
    assert "j1" in model.describe() and urdf.npassive == 1
    q, v, a = np.array([0.4, -0.3]), np.array([0.2, 0.1]), np.array([1.0, -1.0])
    np.testing.assert_allclose(idmpc.rnea(model, idmpc.Data(model), q, v, a), idmpc.rnea(urdf, idmpc.Data(urdf), q, v, a), atol=1e-12)
    with pytest.raises(idmpc.Error, match="j3"):
        model.set_passive("j3")
