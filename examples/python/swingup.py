"""The paper's swing-up (section 4.1) from Python: a four-link arm with a passive tip joint, the
inverse-dynamics OCP solved by C/GMRES in closed loop with idmpc's simulator. Writes swingup.png
(or the path given) and exits 0 when the arm has stayed upright for the last 2 s."""
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import idmpc  # noqa: E402

model = idmpc.build_chain(4, n_passive=1)
nv, dt = model.nv, 1e-3
configuration = idmpc.ConfigurationResidual(model, np.zeros(model.nq))  # upright: q_ref = 0
velocity = idmpc.VariableResidual(idmpc.KnotVariable.VELOCITY, nv)
stage, terminal = idmpc.CostSum(), idmpc.CostSum()
stage.add("configuration", configuration, 1.0)
stage.add("velocity", velocity, 0.1)
stage.add("acceleration", idmpc.VariableResidual(idmpc.KnotVariable.ACCELERATION, nv), 0.005)
stage.add("torque", idmpc.VariableResidual(idmpc.KnotVariable.TORQUE, nv), 1e-4)
terminal.add("configuration", configuration, 1.0)
terminal.add("velocity", velocity, 0.1)
ocp = idmpc.InverseDynamicsOcp(model, stage, terminal, idmpc.InverseDynamicsOcpSettings(N=30))
solver = idmpc.CGmresSolver(ocp, idmpc.CGmresSettings(sampling_period=dt, horizon=idmpc.HorizonLaw(Tf=1.5, alpha=1.0), kmax=5))
controller = idmpc.NmpcController(solver, model)
sim = idmpc.RigidBodySim(model, max_substep=dt)
q, v = np.array([np.pi, 0.0, 0.0, 0.0]), np.zeros(nv)  # hanging down, at rest
sim.reset(q, v)
controller.initialize(0.0, q, v)
times, angles = np.arange(8000) * dt, []
for t in times:
    out = controller.update(t, sim.q, sim.v)
    sim.step(out.torque, dt)
    angles.append(sim.q)
upright = np.all(np.abs(np.array(angles)[times >= 6.0]) < 0.05)
plt.plot(times, angles, label=[f"q{k + 1}" for k in range(nv)])
plt.xlabel("t [s]"), plt.ylabel("joint angle [rad]"), plt.legend()
plt.savefig(sys.argv[1] if len(sys.argv) > 1 else "swingup.png")
print("upright for the last 2 s" if upright else "not upright")
sys.exit(0 if upright else 1)
