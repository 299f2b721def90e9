"""The bindings give the C++ library's results: each function called from Python on the inputs of
tests/python/cpp_reference.cpp equals what that C++ program computed (to rounding: numpy's
arrays may be aligned differently from Eigen's own, which can change Eigen's summation order)."""
import numpy as np
import pytest

import idmpc

MODELS = ["anymal", "arm", "chain:6:2", "odd"]


def close(python, cpp):
    cpp = np.asarray(cpp, dtype=float)
    scale = max(1.0, np.abs(cpp).max()) if cpp.size else 1.0
    assert python.shape == cpp.shape
    assert np.abs(python - cpp).max(initial=0.0) <= 1e-12 * scale


@pytest.mark.parametrize("spec", MODELS)
def test_dynamics_equal_the_cpp_ones(cpp_reference, spec):
    model = idmpc.load_model(spec)
    data = idmpc.Data(model)
    for case in cpp_reference["models"][spec]:
        q = idmpc.random_configuration(model, seed=case["seed"])
        np.testing.assert_array_equal(q, case["q"])  # the same generator, the same draw
        v, a, tau = (np.array(case[k]) for k in ("v", "a", "tau"))
        close(idmpc.rnea(model, data, q, v, a), case["rnea"])
        close(data.tau, case["rnea"])  # the view of Data holds the same
        close(idmpc.aba(model, data, q, v, tau), case["aba"])
        close(idmpc.crba(model, data, q), case["crba"])
        close(idmpc.compute_minverse(model, data, q), case["minv"])
        close(idmpc.non_linear_effects(model, data, q, v), case["nle"])
        close(idmpc.compute_gravity(model, data, q), case["gravity"])
        dtau_dq, dtau_dv, M = idmpc.compute_rnea_derivatives(model, data, q, v, a)
        close(dtau_dq, case["dtau_dq"])
        close(dtau_dv, case["dtau_dv"])
        close(M, case["crba"])
        ddq_dq, ddq_dv, Minv = idmpc.compute_aba_derivatives(model, data, q, v, tau)
        close(ddq_dq, case["ddq_dq"])
        close(ddq_dv, case["ddq_dv"])
        close(Minv, case["minv"])
        close(idmpc.integrate(model, q, v), case["integrate"])
        close(idmpc.difference(model, q, idmpc.integrate(model, q, a)), case["difference"])
        forces = [idmpc.FrameForce(model, k, idmpc.ContactType.POINT) for k in case["force_frames"]]
        f = np.array(case["f"])
        close(idmpc.rnea(model, data, q, v, a, forces=forces, f=f), case["rnea_forces"])
        close(idmpc.compute_rnea_derivatives(model, data, q, v, a, forces=forces, f=f)[3], case["dtau_df"])
        frame = case["frame"]
        idmpc.forward_kinematics(model, data, q, v, a)
        M_frame = idmpc.frame_placement(model, data, frame)
        close(M_frame.rotation, case["frame_rotation"])
        close(M_frame.translation, case["frame_translation"])
        close(idmpc.frame_velocity(model, data, frame, idmpc.ReferenceFrame.LOCAL).vector(), case["frame_velocity_local"])
        J = idmpc.compute_frame_jacobian(model, data, q, frame, idmpc.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        close(J, case["frame_jacobian_lwa"])


def test_the_chain_problem_built_in_python_equals_the_cpp_builder(cpp_reference):
    """The stage model assembled term by term in Python (as examples/python/swingup.py does) gives
    the residual F of the experiments' C++ builder (makeChainProblem)."""
    ref = cpp_reference["chain_problem"]
    model = idmpc.load_model("arm")
    configuration = idmpc.ConfigurationResidual(model, np.zeros(model.nq))
    velocity = idmpc.VariableResidual(idmpc.KnotVariable.VELOCITY, model.nv)
    stage, terminal = idmpc.CostSum(), idmpc.CostSum()
    stage.add("configuration", configuration, ref["Qq"])
    stage.add("velocity", velocity, ref["Qv"])
    stage.add("acceleration", idmpc.VariableResidual(idmpc.KnotVariable.ACCELERATION, model.nv), ref["Qa"])
    stage.add("torque", idmpc.VariableResidual(idmpc.KnotVariable.TORQUE, model.nv), idmpc.Weight.scaled_identity(model.nv, ref["R"]))
    terminal.add("configuration", configuration, np.full(model.nq, ref["Qq"]))
    terminal.add("velocity", velocity, ref["Qv"] * np.eye(model.nv))
    assert stage.names() == ["configuration", "velocity", "acceleration", "torque"] and len(terminal) == 2
    ocp = idmpc.InverseDynamicsOcp(model, stage, terminal, idmpc.InverseDynamicsOcpSettings(N=ref["N"]))
    F = ocp.residual(ref["t"], np.array(ref["x"]), ref["horizon"], np.array(ref["U"]))
    close(F, ref["F"])
