"""``observe_object_orientation: false``: the state's object quaternion reads upright, and a policy trained so stays blind.

Blind wherever it runs: on its own task (the env writes the upright quaternion), on another task given with
``--env`` (the checkpoint policy writes it), and in the exported graph (which writes it before normalising).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from rs_panda_grasp.curriculum import main as curriculum
from rs_panda_grasp.evaluate import evaluate
from rs_panda_grasp.evaluate_format import format_result
from rs_panda_grasp.export import ExportedPolicy, main as export_main
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.policies import CheckpointPolicy
from rs_panda_grasp.rollout import reset_episode
from rs_panda_grasp.tasks.state import OBJECT_QUAT, UPRIGHT_QUAT_XYZW, observes_object_orientation

OTHER = np.r_[0:OBJECT_QUAT.start, OBJECT_QUAT.stop:46]


def _tilt_object(env, degrees: float) -> None:
    """Turn the object about x on its free joint, as a grasp that tips it would."""
    import mujoco

    half = np.radians(degrees) / 2
    addr = env._mj_model.jnt_qposadr[env._mj_model.body_jntadr[env._object_body]]
    env._mj_data.qpos[addr + 3 : addr + 7] = [np.cos(half), np.sin(half), 0.0, 0.0]
    mujoco.mj_forward(env._mj_model, env._mj_data)


def test_the_state_reads_the_object_upright_and_everything_else_as_the_papers_state():
    seeing = make_task("PandaGraspScrewdriver", {"object_xy_range": [0.05, 0.05], "joint_noise": 0.02})
    blind = make_task("PandaGraspScrewdriver", {"object_xy_range": [0.05, 0.05], "joint_noise": 0.02,
                                                 "observe_object_orientation": False})
    reset_episode(seeing, 5), reset_episode(blind, 5)
    rng = np.random.default_rng(0)
    for _ in range(40):
        action = rng.uniform(-1, 1, 8)
        a, ra, *_ = seeing.step_vector(action)
        b, rb, *_ = blind.step_vector(action)
        np.testing.assert_array_equal(b[OTHER], a[OTHER])  # same physics, same state but the quaternion
        assert ra == rb  # the reward does not read the quaternion
        np.testing.assert_array_equal(b[OBJECT_QUAT], UPRIGHT_QUAT_XYZW)
    _tilt_object(seeing, 30.0), _tilt_object(blind, 30.0)
    real = seeing.state_vector()[OBJECT_QUAT]
    assert np.abs(real - UPRIGHT_QUAT_XYZW).max() > 0.2  # the object is visibly turned
    np.testing.assert_array_equal(blind.state_vector()[OBJECT_QUAT], UPRIGHT_QUAT_XYZW)
    seeing.close(), blind.close()


def test_a_bad_value_is_refused_with_the_options_name():
    with pytest.raises(ValueError, match="observe_object_orientation must be true or false, got 'no'"):
        make_task("PandaGraspCube", {"observe_object_orientation": "no"})
    assert observes_object_orientation({}) and observes_object_orientation(None)
    assert not observes_object_orientation({"observe_object_orientation": False})


def _tiny(root, blind: bool):
    options = {"horizon": 40, "object_xy_range": [0.03, 0.03], "joint_noise": 0.02}
    if blind:
        options["observe_object_orientation"] = False
    cfg = {
        "run": "blind" if blind else "seeing",
        "defaults": {"env_options": options, "n_envs": 2, "ppo": {"rollout_steps": 80, "batch_size": 40, "n_epochs": 1},
                     "checkpoint_every": 80, "log_every": 80, "eval_episodes": 1},
        "stages": [{"name": "base", "timesteps": 160}],
    }
    path = root / f"{cfg['run']}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    assert curriculum([str(path), "--runs-dir", str(root / "runs"), "--no-progress"]) == 0
    return root / "runs" / cfg["run"] / "base"


@pytest.fixture(scope="module")
def stages(tmp_path_factory):
    root = tmp_path_factory.mktemp("orientation")
    return {"blind": _tiny(root, True), "seeing": _tiny(root, False)}


def _states_with_turned_objects(recorded_states):
    rng = np.random.default_rng(1)
    states = np.array(recorded_states[:50], dtype=np.float64)
    turned = states.copy()
    q = rng.normal(size=(len(states), 4))
    turned[:, OBJECT_QUAT] = q / np.linalg.norm(q, axis=1, keepdims=True)
    return states, turned


def test_a_blind_policy_acts_the_same_whatever_quaternion_it_is_given_and_its_export_too(stages, recorded_states, tmp_path):
    states, turned = _states_with_turned_objects(recorded_states)
    blind, seeing = CheckpointPolicy(stages["blind"]), CheckpointPolicy(stages["seeing"])
    assert not blind.sees_object_orientation and seeing.sees_object_orientation
    np.testing.assert_array_equal([blind(s) for s in turned], [blind(s) for s in states])
    # the check can fail: a policy that sees the quaternion acts differently on the turned states
    assert np.abs(np.array([seeing(s) for s in turned]) - np.array([seeing(s) for s in states])).max() > 1e-4
    out = tmp_path / "blind.onnx"
    assert export_main([str(stages["blind"]), "-o", str(out)]) == 0
    meta = json.loads((tmp_path / "blind.onnx.json").read_text())
    assert meta["input"]["object_orientation"].startswith("ignored")
    exported = ExportedPolicy(out)
    expected = np.array([blind(s) for s in states])
    np.testing.assert_allclose(exported.act_batch(turned), expected, atol=1e-5, rtol=0)
    np.testing.assert_allclose(exported.act_batch(states), expected, atol=1e-5, rtol=0)
    out_seeing = tmp_path / "seeing.onnx"
    assert export_main([str(stages["seeing"]), "-o", str(out_seeing)]) == 0
    assert json.loads((tmp_path / "seeing.onnx.json").read_text())["input"]["object_orientation"] == "read from the input"
    np.testing.assert_allclose(ExportedPolicy(out_seeing).act_batch(turned), [seeing(s) for s in turned], atol=1e-5, rtol=0)


def test_evaluation_on_another_task_keeps_the_policy_blind_and_says_so(stages):
    """``evaluate --env`` drops the training task's options; the blind policy still ignores the quaternion."""
    blind = evaluate(str(stages["blind"]), env_name="PandaGraspScrewdriver", env_options={"horizon": 30}, episodes=2, seed=3, workers=1)
    assert "observe_object_orientation" not in blind["env_options"]
    assert blind["policy_object_orientation"].startswith("ignored") and "object orientation ignored" in format_result(blind)
    told = evaluate(str(stages["blind"]), env_name="PandaGraspScrewdriver",
                    env_options={"horizon": 30, "observe_object_orientation": False}, episodes=2, seed=3, workers=1)
    assert [e["return"] for e in told["per_episode"]] == [e["return"] for e in blind["per_episode"]]
    seeing = evaluate(str(stages["seeing"]), env_name="PandaGraspScrewdriver", env_options={"horizon": 30}, episodes=1, seed=3, workers=1)
    assert "policy_object_orientation" not in seeing
