"""The dynamics of ANYmal and their analytical derivatives against central finite differences in
numpy: RNEA's and ABA's derivatives in q (tangent coordinates, through integrate), v, a or tau and
the contact forces, and a foot's point Jacobian. Prints the largest relative error of each and
exits 0 when every one is below 1e-6."""
import sys

import numpy as np

import idmpc

model = idmpc.load_model("anymal")
data = idmpc.Data(model)
rng = np.random.default_rng(3)
q = idmpc.random_configuration(model, seed=3)
v, a, tau = rng.standard_normal(model.nv), rng.standard_normal(model.nv), 10 * rng.standard_normal(model.nv)
feet = [idmpc.FrameForce(model, name) for name in ("LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT")]
f = 50 * rng.standard_normal(3 * len(feet))
eps = 1e-6


def jacobian(fn, x, step):
    """Central differences of fn around x along each tangent direction e_k (step(x, dx))."""
    columns = [(fn(step(x, eps * e)) - fn(step(x, -eps * e))) / (2 * eps) for e in np.eye(model.nv)]
    return np.column_stack(columns)


def plus(x, dx):
    return x + dx


def on_manifold(x, dx):
    return idmpc.integrate(model, x, dx)


def relative(analytical, numerical):
    return np.abs(analytical - numerical).max() / max(1.0, np.abs(numerical).max())


rnea = lambda q_, v_, a_: idmpc.rnea(model, data, q_, v_, a_, forces=feet, f=f)  # noqa: E731
dtau_dq, dtau_dv, M, dtau_df = idmpc.compute_rnea_derivatives(model, data, q, v, a, forces=feet, f=f)
errors = {
    "d rnea / d q": relative(dtau_dq, jacobian(lambda x: rnea(x, v, a), q, on_manifold)),
    "d rnea / d v": relative(dtau_dv, jacobian(lambda x: rnea(q, x, a), v, plus)),
    "d rnea / d a = M": relative(M, jacobian(lambda x: rnea(q, v, x), a, plus)),
    "d rnea / d f": relative(dtau_df, np.column_stack(
        [(idmpc.rnea(model, data, q, v, a, forces=feet, f=f + eps * e) - idmpc.rnea(model, data, q, v, a, forces=feet, f=f - eps * e))
         / (2 * eps) for e in np.eye(f.size)])),
}
aba = lambda q_, v_, t_: idmpc.aba(model, data, q_, v_, t_)  # noqa: E731
ddq_dq, ddq_dv, Minv = idmpc.compute_aba_derivatives(model, data, q, v, tau)
errors["d aba / d q"] = relative(ddq_dq, jacobian(lambda x: aba(x, v, tau), q, on_manifold))
errors["d aba / d v"] = relative(ddq_dv, jacobian(lambda x: aba(q, x, tau), v, plus))
errors["d aba / d tau = M^-1"] = relative(Minv, jacobian(lambda x: aba(q, v, x), tau, plus))
errors["M^-1 M = I"] = relative(Minv @ idmpc.crba(model, data, q), np.eye(model.nv))


def foot(x):
    idmpc.forward_kinematics(model, data, x)
    return idmpc.frame_placement(model, data, "LF_FOOT").translation


J = idmpc.compute_frame_jacobian(model, data, q, "LF_FOOT", idmpc.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3]
errors["LF_FOOT point Jacobian"] = relative(J, jacobian(foot, q, on_manifold))
for name, error in errors.items():
    print(f"{name:24s} {error:.2e}")
sys.exit(0 if max(errors.values()) < 1e-6 else 1)
