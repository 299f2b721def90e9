"""Real robots from Python (docs/robot_file.md, docs/conventions.md "Frames"): robot files,
loader warnings and strict, mimic joints, typed frames and locked joints."""
import numpy as np
import pytest

import idmpc

DIR = idmpc.model_directory()


def test_every_shipped_robot_file_loads():
    sizes = {"anymal/anymal.yaml": 18, "anymal_c/anymal_c.yaml": 18, "go1/go1.yaml": 18,
             "solo12/solo12.yaml": 18, "talos/talos.yaml": 20, "panda/panda.yaml": 8}
    for path, nv in sizes.items():
        robot = idmpc.load_robot_file(f"{DIR}/{path}")
        assert isinstance(robot, idmpc.RobotDescription) and robot.model.nv == nv, path
        assert robot.q_standing.shape == (robot.model.nq,)
        assert robot.path.endswith(path) and robot.urdf_path.endswith(".urdf") and robot.name
        assert robot.name in robot.describe()
    go1 = idmpc.load_robot_file(f"{DIR}/go1/go1.yaml")
    assert [f.name for f in go1.feet] == ["FL_foot", "FR_foot", "RL_foot", "RR_foot"]
    assert all(isinstance(f, idmpc.RobotFoot) and f.kind == idmpc.FootKind.POINT and f.radius == 0.02
               for f in go1.feet)
    assert 0.2 < go1.standing_height < 0.35 and "standing" in go1.srdf_states and go1.srdf_path.endswith(".srdf")
    assert any("tiny mass" in w for w in go1.model.load_warnings)
    talos = idmpc.load_robot_file(f"{DIR}/talos/talos.yaml")
    assert talos.feet[0].kind == idmpc.FootKind.SURFACE and (talos.feet[0].sole_length, talos.feet[0].sole_width) == (0.2, 0.1)
    assert "arm_left_1_joint" in talos.locked_joints
    with pytest.raises(idmpc.Error, match="strict"):
        idmpc.load_robot_file(f"{DIR}/go1/go1.yaml", strict=True)


def test_urdf_options_and_typed_frames():
    panda = idmpc.load_urdf(f"{DIR}/panda/panda.urdf")
    assert panda.nv == 8 and any("panda_finger_joint2" in w for w in panda.load_warnings)
    assert idmpc.load_urdf(f"{DIR}/panda/panda.urdf", mimic="independent").nv == 9
    with pytest.raises(idmpc.Error, match="strict"):
        idmpc.load_urdf(f"{DIR}/panda/panda.urdf", strict=True)
    with pytest.raises(idmpc.Error, match="mimic"):
        idmpc.load_urdf(f"{DIR}/panda/panda.urdf", mimic="coupled")
    anymal_c = idmpc.load_urdf(f"{DIR}/anymal_c/anymal.urdf", floating=True)
    with pytest.raises(idmpc.Error, match="ambiguous"):
        anymal_c.frame_index("LF_HAA")
    joint = anymal_c.frame_index("LF_HAA", idmpc.FrameKind.JOINT)
    assert joint == anymal_c.frame_index("LF_HAA@joint") and anymal_c.frames[joint].kind == idmpc.FrameKind.JOINT
    assert anymal_c.frames[anymal_c.frame_index("LF_HAA@body")].kind == idmpc.FrameKind.BODY


def test_lock_joints_holds_the_dynamics():
    model = idmpc.load_model("anymal")
    q = idmpc.neutral_configuration(model)
    lf = ["LF_HAA", "LF_HFE", "LF_KFE"]
    q[7:10] = [0.1, 0.6, -1.1]
    reduced = idmpc.lock_joints(model, lf, q)
    assert reduced.nv == model.nv - 3
    keep = [i for i in range(model.nv) if i not in range(6, 9)]
    qr = np.delete(q, [7, 8, 9])
    g_full = idmpc.rnea(model, idmpc.Data(model), q, np.zeros(model.nv), np.zeros(model.nv))[keep]
    g_red = idmpc.rnea(reduced, idmpc.Data(reduced), qr, np.zeros(reduced.nv), np.zeros(reduced.nv))
    assert np.allclose(g_red, g_full, atol=1e-9)
    with pytest.raises(idmpc.Error, match="nope"):
        idmpc.lock_joints(model, ["nope"], q)
