"""Bad arrays give a clear idmpc.Error or TypeError that names the function and the argument;
good ones are read without a copy where they can be, and results never alias each other."""
import numpy as np
import pytest

import idmpc


@pytest.fixture(scope="module")
def anymal():
    model = idmpc.load_model("anymal")
    return model, idmpc.Data(model), idmpc.neutral_configuration(model), np.zeros(model.nv)


@pytest.mark.parametrize(
    "bad, kind, words",
    [
        (lambda q: q.astype(np.float32), idmpc.Error, ["rnea", "'q'", "float32", "float64"]),
        (lambda q: q.astype(np.int64), idmpc.Error, ["rnea", "'q'", "int64"]),
        (lambda q: q[:-1], idmpc.Error, ["rnea", "'q'", "(18,)", "(19,)"]),
        (lambda q: q.reshape(1, -1), idmpc.Error, ["rnea", "'q'", "(1, 19)"]),
        (lambda q: np.repeat(q, 2)[::2], idmpc.Error, ["rnea", "'q'", "not contiguous", "ascontiguousarray"]),
        (lambda q: q.astype(">f8"), idmpc.Error, ["rnea", "'q'", "big-endian"]),
        (lambda q: None, TypeError, ["rnea", "'q'", "None"]),
        (lambda q: "q", TypeError, ["rnea", "'q'", "str"]),
        (lambda q: [1.0, "x"], TypeError, ["rnea", "'q'"]),
    ],
)
def test_bad_configuration_names_the_argument(anymal, bad, kind, words):
    model, data, q, v = anymal
    with pytest.raises(kind) as e:
        idmpc.rnea(model, data, bad(q), v, v)
    for w in words:
        assert w in str(e.value)


def test_each_argument_is_named(anymal):
    model, data, q, v = anymal
    for position, name in enumerate(["q", "v", "a"]):
        args = [q, v, v]
        args[position] = args[position].astype(np.float32)
        with pytest.raises(idmpc.Error, match=f"'{name}'"):
            idmpc.rnea(model, data, *args)
    with pytest.raises(idmpc.Error, match="'tau'"):
        idmpc.aba(model, data, q, v, np.zeros(3))
    with pytest.raises(idmpc.Error, match="'q1'"):
        idmpc.difference(model, q, q[:5])
    with pytest.raises(idmpc.Error, match="'f'"):
        idmpc.rnea(model, data, q, v, v, forces=[idmpc.FrameForce(model, "LF_FOOT")], f=np.zeros(4))
    with pytest.raises(idmpc.Error, match="both 'forces' and 'f'"):
        idmpc.rnea(model, data, q, v, v, forces=[idmpc.FrameForce(model, "LF_FOOT")])


def test_lists_and_error_types(anymal):
    model, data, q, v = anymal
    tau = idmpc.rnea(model, data, list(q), tuple(v), [0.0] * model.nv)  # sequences are converted
    np.testing.assert_array_equal(tau, idmpc.rnea(model, data, q, v, v))
    assert issubclass(idmpc.Error, ValueError)
    with pytest.raises(idmpc.Error, match="LF_FOOTX"):
        idmpc.frame_placement(model, data, "LF_FOOTX")
    with pytest.raises(idmpc.Error, match="out of range"):
        idmpc.frame_placement(model, data, 10_000)
    with pytest.raises(TypeError, match="frame"):
        idmpc.frame_placement(model, data, 1.5)
    with pytest.raises(idmpc.Error, match="another model"):
        idmpc.rnea(model, idmpc.Data(idmpc.build_chain(2)), q, v, v)
    with pytest.raises(idmpc.Error, match="'rotation'"):
        idmpc.SE3(np.eye(4), np.zeros(3))
    with pytest.raises(idmpc.Error, match="'weight'"):
        idmpc.CostSum().add("v", idmpc.VariableResidual(idmpc.KnotVariable.VELOCITY, model.nv), np.ones(3))
    with pytest.raises(TypeError, match="Reference.function"):
        idmpc.FrameTranslationResidual(model, "LF_FOOT", lambda t: np.zeros(3))
    with pytest.raises(TypeError, match="no setting 'horizn'"):
        idmpc.CGmresSettings(horizn=1.0)
    with pytest.raises(idmpc.Error, match="n must be >= 0"):
        idmpc.Weight.scaled_identity(-1, 1.0)


def test_indices_are_checked_and_copies_are_copies():
    model = idmpc.build_chain(2)
    cost = idmpc.CostSum()
    cost.add("v", idmpc.VariableResidual(idmpc.KnotVariable.VELOCITY, model.nv), 1.0)
    ocp = idmpc.InverseDynamicsOcp(model, cost, idmpc.CostSum(), idmpc.InverseDynamicsOcpSettings(N=3))
    fd = idmpc.ForwardDynamicsOcp(model, cost, idmpc.CostSum(), idmpc.ForwardDynamicsOcpSettings(N=3))
    ocp.residual(0.0, np.zeros(4), 0.3, np.zeros(ocp.dim_u))
    fd.residual(0.0, np.zeros(4), 0.3, np.zeros(fd.dim_u))
    assert ocp.q(3).shape == (2,) and fd.a(2).shape == (2,)
    for call in (lambda: ocp.q(4), lambda: ocp.v(-1), lambda: ocp.u(3), lambda: ocp.contact_error(3),
                 lambda: fd.q(4), lambda: fd.v(-1), lambda: fd.a(3)):
        with pytest.raises(idmpc.Error, match="out of range"):
            call()
    settings = idmpc.InverseDynamicsOcpSettings(contacts=[idmpc.Contact("tip")])
    assert isinstance(settings.contacts, tuple) and settings.contacts[0].frame == "tip"  # read: a copy, not a live list
    mpc = idmpc.NewtonMpc(idmpc.MultipleShootingProblem(ocp), idmpc.NewtonMpcSettings(horizon=idmpc.HorizonLaw(Tf=0.3, alpha=0.0, floor=1e-3)))
    mpc.initialize(0.0, np.zeros(4))
    held = mpc.solution
    held.q = [np.zeros(1)]  # changes the copy only
    assert mpc.update(0.001, np.zeros(4)) == idmpc.SolverStatus.OK and len(mpc.solution.q) == 4


def test_results_are_fresh_and_data_fields_are_views(anymal):
    model, data, q, v = anymal
    first = idmpc.rnea(model, data, q, v, v)
    view = data.tau
    second = idmpc.rnea(model, data, q, np.ones(model.nv), v)
    assert not np.array_equal(first, second)  # the first result was not overwritten
    np.testing.assert_array_equal(view, second)  # the view follows Data
    view[0] = 123.0
    assert data.tau[0] == 123.0
    assert first.dtype == np.float64 and first.flags.c_contiguous and first.shape == (model.nv,)
    M = idmpc.crba(model, data, q)
    assert M.shape == (model.nv, model.nv) and np.allclose(M, M.T)


def test_the_controller_answers_bad_measurements_with_a_status():
    """update() raises for nothing numeric: NaN, wrong sizes and float32 reach the controller,
    which gives its status and the safe torque (the control loop never throws)."""
    model = idmpc.build_chain(2)
    cost = idmpc.CostSum()
    cost.add("v", idmpc.VariableResidual(idmpc.KnotVariable.VELOCITY, model.nv), 1.0)
    ocp = idmpc.InverseDynamicsOcp(model, cost, idmpc.CostSum(), idmpc.InverseDynamicsOcpSettings(N=5))
    controller = idmpc.NmpcController(idmpc.CGmresSolver(ocp), model)
    q = np.zeros(model.nq)
    out = controller.update(0.0, q, q)
    assert out.status == idmpc.ControlStatus.NOT_INITIALIZED and np.all(out.torque == 0)
    assert controller.initialize(0.0, q, q) == idmpc.SolverStatus.OK
    for bad_q in ([np.nan, 0.0], np.zeros(5), np.zeros(2, dtype=np.float32) * np.nan):
        out = controller.update(0.001, bad_q, q)
        assert out.status == idmpc.ControlStatus.NON_FINITE_INPUT
        assert np.all(np.isfinite(out.torque))
    assert controller.update(0.001, q.astype(np.float32), q).status == idmpc.ControlStatus.OK
    with pytest.raises(TypeError, match="'q'"):
        controller.update(0.002, None, q)
