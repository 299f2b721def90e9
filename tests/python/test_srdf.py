"""The SRDF reader from Python (docs/conventions.md, "SRDF"): ANYmal C's SRDF, its standing state
written into ANYmal B's configuration, and errors that name the element and the value."""
import numpy as np
import pytest

import idmpc


@pytest.fixture(scope="module")
def anymal_c_srdf():
    return idmpc.read_srdf(idmpc.model_directory() + "/anymal_c/anymal.srdf")


def test_states_and_pairs(anymal_c_srdf):
    srdf = anymal_c_srdf
    assert isinstance(srdf, idmpc.Srdf) and isinstance(srdf.group_states[0], idmpc.SrdfGroupState)
    assert srdf.robot == "anymal" and srdf.source.endswith("anymal_c/anymal.srdf")
    assert [s.name for s in srdf.group_states] == ["standing"]
    assert srdf.has_group_state("standing") and not srdf.has_group_state("sitting")
    standing = srdf.group_state("standing")
    assert standing.group == "whole_body" and len(standing.joint_values) == 13
    assert standing.joint_values["root_joint"] == [0.0, 0.0, 0.528, 0.0, 0.0, 0.0, 1.0]
    assert standing.joint_values["LF_HAA"] == [-0.1]
    assert len(srdf.disabled_collisions) == 270
    assert srdf.disabled_collisions[0] == ("LF_FOOT", "LF_HFE", "Never")
    assert "standing" in repr(standing) and "270" in repr(srdf)


def test_group_state_configuration(anymal_c_srdf):
    model = idmpc.load_model("anymal")  # ANYmal B: the same leg joint names as ANYmal C
    q = idmpc.group_state_configuration(model, anymal_c_srdf, "standing")
    assert isinstance(q, np.ndarray) and q.shape == (model.nq,)
    np.testing.assert_array_equal(q[:7], [0.0, 0.0, 0.528, 0.0, 0.0, 0.0, 1.0])
    assert q[model.joints[model.joint_index("LF_HFE")].idx_q] == 0.7
    srdf = idmpc.read_srdf_from_string(
        '<robot name="r"><group_state name="s" group="g"><joint name="LF_KFE" value="-1.2"/>'
        '<joint name="gripper" value="0"/></group_state></robot>', "hand.srdf")
    q, skipped = idmpc.group_state_configuration(model, srdf, "s", return_skipped=True)
    assert skipped == ["gripper"] and q[model.joints[model.joint_index("LF_KFE")].idx_q] == -1.2
    np.testing.assert_array_equal(q[:7], idmpc.neutral_configuration(model)[:7])


def test_errors_name_the_element_and_value(anymal_c_srdf):
    model = idmpc.load_model("anymal")
    with pytest.raises(idmpc.Error, match="no group_state 'sitting'; the states are: standing"):
        idmpc.group_state_configuration(model, anymal_c_srdf, "sitting")
    bad_value = '<robot><group_state name="s" group="g"><joint name="a" value="1.5x"/></group_state></robot>'
    with pytest.raises(idmpc.Error, match=r"""<joint name="a" value="1.5x"> at line 1: '1.5x' is not"""):
        idmpc.read_srdf_from_string(bad_value, "t.srdf")
    srdf = idmpc.read_srdf_from_string(
        '<robot><group_state name="s" group="g"><joint name="LF_KFE" value="10"/></group_state></robot>')
    with pytest.raises(idmpc.Error, match=r"joint 'LF_KFE' = 10 is outside its position range \[-9.42, 9.42\]"):
        idmpc.group_state_configuration(model, srdf, "s")
    with pytest.raises(idmpc.Error, match="SRDF file '/nonexistent.srdf' cannot be opened"):
        idmpc.read_srdf("/nonexistent.srdf")
