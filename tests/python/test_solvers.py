"""The solvers, the controller and the plants from Python: the Newton solver to a KKT point, the
Newton real-time iteration swinging the arm up in closed loop, C/GMRES driven by hand, and the
simulators against each other."""
import inspect
import subprocess
import sys

import numpy as np
import pytest

import idmpc


def swingup_ocp(model, fd=False, N=30, torque_limit=None):
    configuration = idmpc.ConfigurationResidual(model, np.zeros(model.nq))
    velocity = idmpc.VariableResidual(idmpc.KnotVariable.VELOCITY, model.nv)
    stage, terminal = idmpc.CostSum(), idmpc.CostSum()
    stage.add("configuration", configuration, 1.0)
    stage.add("velocity", velocity, 0.1)
    stage.add("torque", idmpc.VariableResidual(idmpc.KnotVariable.TORQUE, model.nactuated if fd else model.nv), 1e-4)
    terminal.add("configuration", configuration, 1.0)
    terminal.add("velocity", velocity, 0.1)
    limits = [idmpc.TorqueLimits(model, torque_limit)] if torque_limit else []
    if fd:
        settings = idmpc.ForwardDynamicsOcpSettings(N=N, acceleration_weight=idmpc.Weight.scaled_identity(model.nv, 0.005))
        return idmpc.ForwardDynamicsOcp(model, stage, terminal, settings, limits)
    stage.add("acceleration", idmpc.VariableResidual(idmpc.KnotVariable.ACCELERATION, model.nv), 0.005)
    return idmpc.InverseDynamicsOcp(model, stage, terminal, idmpc.InverseDynamicsOcpSettings(N=N), limits)


@pytest.mark.parametrize("fd", [False, True])
def test_newton_solves_to_a_kkt_point(fd):
    model = idmpc.load_model("arm")
    ocp = swingup_ocp(model, fd=fd, N=10, torque_limit=30.0)
    problem = idmpc.ForwardDynamicsShootingProblem(ocp) if fd else idmpc.MultipleShootingProblem(ocp)
    x = np.array([0.5, -0.3, 0.2, 0.1, 0.0, 0.0, 0.0, 0.0])
    z = problem.iterate_at_state(x)
    assert len(z.q) == problem.N + 1 and problem.ni == 2 * model.nactuated and problem.nx == 2 * model.nv
    assert problem.nw == (model.nactuated if fd else model.nv) and problem.m == (0 if fd else model.npassive)
    solver = idmpc.NewtonSolver(problem, idmpc.NewtonSettings(kkt_tolerance=1e-8, max_iterations=100))
    status = solver.solve(0.0, x, 0.5, z)
    assert status == idmpc.SolverStatus.OK, solver.kkt_history
    assert solver.kkt_residual() < 1e-8 and 1 <= solver.iterations < len(solver.kkt_history)
    assert 0 < solver.barrier < 1e-3 and len(solver.step_history) == solver.iterations
    np.testing.assert_array_equal(z.q[0], x[:4])  # z was updated in place from the cold start
    problem.check_iterate(z)
    assert min(np.min(s) for s in z.slack) > 0 and min(np.min(d) for d in z.dual) > 0
    e = problem.evaluate(0.0, x, 0.5, z)
    assert e.violation < 1e-6 and np.isfinite(e.cost) and np.isfinite(e.barrier)
    tau = problem.applied_torque(x, 0.0, z)
    assert tau.shape == (4,) and tau[3] == 0.0 and np.all(np.abs(tau) <= 30.0 + 1e-6)
    copy = z.copy()
    copy.q = [np.zeros(4)] * (problem.N + 1)
    assert not np.array_equal(copy.q[1], z.q[1])
    with pytest.raises(idmpc.Error):
        copy.v = [np.zeros(3)] * (problem.N + 1)
        problem.check_iterate(copy)


def test_newton_real_time_iteration_swings_the_arm_up():
    model = idmpc.load_model("arm")
    ocp = swingup_ocp(model)
    problem = idmpc.MultipleShootingProblem(ocp)
    dt = 1e-3
    mpc = idmpc.NewtonMpc(problem, idmpc.NewtonMpcSettings(sampling_period=dt, horizon=idmpc.HorizonLaw(Tf=1.5, alpha=0.0, floor=1e-3)))
    q, v = np.array([np.pi, 0, 0, 0.0]), np.zeros(4)
    assert mpc.initialize(0.0, np.concatenate([q, v])) in (idmpc.SolverStatus.OK, idmpc.SolverStatus.NOT_CONVERGED)
    assert mpc.initialized() and mpc.horizon(0.0) == pytest.approx(1.5) and mpc.dim_x == 8
    controller = idmpc.NmpcController(mpc, model)
    sim = idmpc.RigidBodySim(model, max_substep=dt)
    sim.reset(q, v)
    upright_since = None
    for k in range(6000):
        measured = np.concatenate([sim.q, sim.v])
        out = controller.update(k * dt, sim.q, sim.v)
        assert out.status == idmpc.ControlStatus.OK and out.iterations <= 1 and out.update_ms > 0  # 0: already converged
        sim.step(out.torque, dt)
        if np.abs(sim.q).max() < 0.05 and np.abs(sim.v).max() < 0.1:
            upright_since = upright_since if upright_since is not None else sim.time
        else:
            upright_since = None
    assert upright_since is not None and upright_since < 4.5
    assert controller.solver.residual_norm < 1e-2 and controller.solver.last_iterations <= 1
    assert mpc.solution_u().shape == (ocp.dim_u,) and len(mpc.solution.q) == 31
    np.testing.assert_allclose(mpc.applied_torque(measured, 0.0), out.torque, rtol=1e-12)
    assert not controller.failed()


def test_cgmres_by_hand_and_the_controller_api():
    model = idmpc.load_model("arm")
    ocp = swingup_ocp(model, fd=True, N=10)
    settings = idmpc.CGmresSettings(sampling_period=1e-3, horizon=idmpc.HorizonLaw(Tf=0.5, alpha=1.0), kmax=10)
    solver = idmpc.CGmresSolver(ocp, settings)
    x = np.array([0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert solver.initialize(0.0, x) == idmpc.SolverStatus.OK and solver.initialized()
    assert solver.update(0.001, x) == idmpc.SolverStatus.OK
    assert solver.dim_u == ocp.dim_u == solver.solution.size == solver.solution_rate.size == solver.residual.size
    assert solver.residual_norm < 1e-3 and solver.last_iterations >= 1 and solver.last_gmres_relative_residual < 1
    assert solver.horizon(1.0) == pytest.approx(0.5 * (1 - np.exp(-1.0))) and solver.dim_x == 8
    np.testing.assert_allclose(solver.applied_torque(x), ocp.torque(solver.solution))
    solver.set_solution(np.zeros(ocp.dim_u))
    np.testing.assert_array_equal(solver.solution, 0.0)
    controller = idmpc.NmpcController(solver, model, idmpc.NmpcSettings(torque_limit=np.full(4, 1e-6), latch_failure=False))
    np.testing.assert_array_equal(controller.torque_limit, 1e-6)
    controller.set_safe_torque(np.zeros(4))
    np.testing.assert_array_equal(controller.safe_torque, 0.0)
    solver.initialize(0.0, x)
    out = controller.update(0.001, x[:4], x[4:])  # the gravity torque is past 1e-6 N m
    assert out.status == idmpc.ControlStatus.TORQUE_LIMIT and np.all(out.torque == 0.0)
    controller.reset()
    assert controller.initialize(0.0, x[:4], x[4:]) == idmpc.SolverStatus.OK  # through the solver
    assert controller.solver is not None and controller.solver.initialized()
    settings = idmpc.NmpcSettings(delay=0.002)
    assert settings.delay == 0.002 and settings.latch_failure


def test_the_plants_agree_and_take_pushes():
    model = idmpc.load_model("arm")
    q, v, tau = np.array([0.3, -0.2, 0.1, 0.0]), np.zeros(4), np.array([1.0, -1.0, 0.5, 9.0])
    rbd = idmpc.RigidBodySim(model, max_substep=1e-4)
    rbd.reset(q, v)
    for _ in range(100):
        rbd.step(tau, 1e-3)
    assert rbd.time == pytest.approx(0.1) and rbd.failure == "" and rbd.model.nv == 4
    if not hasattr(idmpc, "MujocoSim"):
        pytest.skip("idmpc built without MuJoCo")
    mj = idmpc.MujocoSim(model, idmpc.model_directory() + "/arm/arm.xml", 1e-4)
    mj.reset(q, v)
    for _ in range(100):
        mj.step(tau, 1e-3)
    assert mj.timestep == 1e-4 and mj.failure == ""
    np.testing.assert_allclose(mj.q, rbd.q, atol=1e-4)  # RK4 in both, the same dynamics
    mj.forward()
    assert mj.position("tip").shape == (3,) and mj.lowest_collision_point() > -10
    for sim in (rbd, mj):
        assert sim.body_mass("link2") == pytest.approx(1.0)
        sim.scale_body_mass("link2", 2.0)
        sim.add_payload("link4", 0.5, [0.0, 0.0, 1.0])
        assert sim.body_mass("link2") == pytest.approx(2.0) and sim.body_mass("link4") == pytest.approx(1.5)
        sim.reset(np.zeros(4), np.zeros(4))
        push = idmpc.ExternalWrench("link4", force=[5.0, 0.0, 0.0], t_begin=0.0, t_end=0.05)
        push.torque = [0.0, 0.0, 0.0]
        assert push.body == "link4" and push.t_end == 0.05 and push.force[0] == 5.0 and push.t_begin == 0.0
        sim.add_external_wrench(push)
        sim.step(np.zeros(4), 0.01)
        assert sim.v[0] > 0  # pushed along +x: the upright arm tips forward (about +y)
        sim.clear_external_wrenches()
    with pytest.raises(idmpc.Error, match="nope"):
        rbd.scale_body_mass("nope", 2.0)


def test_iterates_from_a_single_shooting_solution():
    model = idmpc.load_model("arm")
    ocp = swingup_ocp(model, N=5)
    problem = idmpc.MultipleShootingProblem(ocp)
    x = np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    U = 0.01 * np.arange(ocp.dim_u)
    z = problem.iterate_from_u(x, 0.5, U)
    np.testing.assert_allclose(z.a[2], U[ocp.block(2, "a")])
    ocp.residual(0.0, x, 0.5, U)  # its rollout is the iterate's states
    np.testing.assert_allclose(z.q[5], ocp.q(5), atol=1e-14)
    empty = problem.create_iterate()
    assert len(empty.a) == 5 and len(empty.f) == 5 and empty.f[0].size == 0


def test_thread_requests_are_lowered_and_sizes_checked_before_allocating():
    """More threads than cores are lowered to the cores (docs/layers.md, "Threads"): before,
    InverseDynamicsOcpSettings(N=1000, threads=1000) started 1000 threads, and
    ForwardDynamicsShootingProblem(ocp, 10**6) hung once a thread could not be created. And the
    swing-up's C/GMRES at N = 10000 (a Newton-GMRES basis of 40 GB) is refused with the figure
    under a 1 GB address-space margin, instead of a MemoryError. In a subprocess with a timeout,
    so that a hang fails the test and the limit stays there."""
    code = "import os, resource\nimport numpy as np\nimport idmpc\n" + inspect.getsource(swingup_ocp) + """
cores = os.cpu_count()
model = idmpc.load_model("arm")
ocp = idmpc.InverseDynamicsOcp(model, idmpc.CostSum(), idmpc.CostSum(),
                               idmpc.InverseDynamicsOcpSettings(N=1000, threads=1000))
assert ocp.threads == min(cores, 1000), ocp.threads
fd = idmpc.ForwardDynamicsShootingProblem(swingup_ocp(model, fd=True, N=50), 10**6)
assert fd.threads == min(cores, 50), fd.threads
big = swingup_ocp(model, N=10000)
size = open("/proc/self/statm").read().split()[0]
margin = int(size) * os.sysconf("SC_PAGE_SIZE") + 10**9
resource.setrlimit(resource.RLIMIT_AS, (margin, resource.getrlimit(resource.RLIMIT_AS)[1]))
try:
    idmpc.CGmresSolver(big, idmpc.CGmresSettings())
    raise SystemExit("no error")
except idmpc.Error as e:
    assert "would need about 40 GB" in str(e) and "ulimit -v" in str(e), str(e)
"""
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr


def test_the_formulation_and_the_solver_are_two_choices():
    """make_mpc_solver builds either solver for either formulation; each runs in the one controller."""
    arm = idmpc.load_model("arm")
    cost = idmpc.CostSum()
    cost.add("v", idmpc.VariableResidual(idmpc.KnotVariable.VELOCITY, arm.nv), 1.0)
    problems = {"id": idmpc.InverseDynamicsOcp(arm, cost, idmpc.CostSum(), idmpc.InverseDynamicsOcpSettings(N=5)),
                "fd": idmpc.ForwardDynamicsOcp(arm, cost, idmpc.CostSum(), idmpc.ForwardDynamicsOcpSettings(N=5))}
    x = np.zeros(8)
    for name, ocp in problems.items():
        for kind, cls in ((idmpc.SolverKind.CGMRES, idmpc.CGmresSolver), (idmpc.SolverKind.NEWTON, idmpc.NewtonMpc)):
            stack = idmpc.make_mpc_solver(ocp, idmpc.MpcSolverSettings(kind=kind))
            assert isinstance(stack, idmpc.MpcSolverStack) and isinstance(stack.solver, cls), (name, kind)
            assert (stack.problem is None) == (kind == idmpc.SolverKind.CGMRES)
            controller = idmpc.NmpcController(stack.solver, arm, idmpc.NmpcSettings(torque_limit=np.full(4, np.inf)))
            assert controller.initialize(0.0, x[:4], x[4:]) == idmpc.SolverStatus.OK, (name, kind)
            assert controller.update(0.001, x[:4], x[4:]).status == idmpc.ControlStatus.OK, (name, kind)
    with pytest.raises(idmpc.Error, match="makeIpoptMpc"):
        idmpc.make_mpc_solver(problems["id"], idmpc.MpcSolverSettings(kind=idmpc.SolverKind.IPOPT))
