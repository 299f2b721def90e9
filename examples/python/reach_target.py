"""A user's own robot: a 7-joint arm loaded from its URDF (examples/arm7.urdf) reaches for a target
moving on a circle, by the inverse-dynamics NMPC (C/GMRES) in closed loop with idmpc's simulator.
The costs: the tool's placement against the moving target (a Reference that is a Python function
of time), joint velocities, accelerations and torques. Exits 0 when the tool has stayed within
1 cm of the target over the last two seconds.

    reach_target.py [path/to/arm7.urdf]
"""
import os
import sys

import numpy as np

import idmpc

DOWN = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])  # the tool pointing down


def target(t):
    """0.1 m circle in a vertical plane in front of the arm, one turn in 5 s."""
    w = 2 * np.pi / 5
    return idmpc.SE3(DOWN, [0.5, 0.1 * np.sin(w * t), 0.6 - 0.1 * np.cos(w * t)])


here = os.path.dirname(os.path.abspath(__file__))
model = idmpc.load_urdf(sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "arm7.urdf"))
nv, dt = model.nv, 1e-3
reach = idmpc.FramePlacementResidual(
    model, "tool0", idmpc.Reference.function(7, lambda t: idmpc.placement_to_vector(target(t))))
w_reach = np.array([2000, 2000, 2000, 50, 50, 50.0])  # position (m) weighs more than orientation (rad)
stage, terminal = idmpc.CostSum(), idmpc.CostSum()
stage.add("reach", reach, w_reach)
stage.add("velocity", idmpc.VariableResidual(idmpc.KnotVariable.VELOCITY, nv), 1.0)
stage.add("acceleration", idmpc.VariableResidual(idmpc.KnotVariable.ACCELERATION, nv), 0.01)
stage.add("torque", idmpc.VariableResidual(idmpc.KnotVariable.TORQUE, nv), 1e-4)
terminal.add("reach", reach, w_reach)
ocp = idmpc.InverseDynamicsOcp(model, stage, terminal, idmpc.InverseDynamicsOcpSettings(N=20, terminal_ramp=0.2))
solver = idmpc.CGmresSolver(ocp, idmpc.CGmresSettings(sampling_period=dt, horizon=idmpc.HorizonLaw(Tf=0.5, alpha=1.0), kmax=8))
controller = idmpc.NmpcController(solver, model)  # torques within the URDF's efforts
sim = idmpc.RigidBodySim(model, max_substep=dt)
q = np.array([0.0, 0.3, 0.0, 1.5, 0.0, 1.34, 0.0])  # the tool 5.7 cm from the start of the circle
sim.reset(q, np.zeros(nv))
controller.initialize(0.0, q, np.zeros(nv))

data, worst = idmpc.Data(model), 0.0
for k in range(8000):
    t = k * dt
    out = controller.update(t, sim.q, sim.v)
    if out.status != idmpc.ControlStatus.OK:
        print(f"t = {t:.3f} s: {out.status.name}")
    sim.step(out.torque, dt)
    idmpc.forward_kinematics(model, data, sim.q)
    error = np.linalg.norm(idmpc.frame_placement(model, data, "tool0").translation - target(t + dt).translation)
    if k % 1000 == 999:
        print(f"t = {t + dt:.0f} s: tool {1e3 * error:.1f} mm from the target")
    if t >= 6.0:
        worst = max(worst, error)
print(f"largest error over the last 2 s: {1e3 * worst:.2f} mm ({'tracked' if worst < 0.01 else 'not tracked'})")
sys.exit(0 if worst < 0.01 else 1)
