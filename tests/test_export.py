"""Exported policies (ONNX, TorchScript) act exactly as their checkpoint, and bad input fails cleanly."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from rs_panda_grasp.curriculum import main as curriculum
from rs_panda_grasp.evaluate import evaluate
from rs_panda_grasp.export import ExportError, ExportedPolicy, export, main as export_main
from rs_panda_grasp.policies import CheckpointPolicy, load

TINY = {
    "run": "tiny",
    "defaults": {
        "env_options": {"horizon": 40, "object_xy_range": [0.03, 0.03], "joint_noise": 0.02},
        "n_envs": 2,
        "ppo": {"rollout_steps": 80, "batch_size": 40, "n_epochs": 1},
        "checkpoint_every": 80,
        "log_every": 80,
        "eval_episodes": 1,
    },
    "stages": [{"name": "base", "timesteps": 160}],
}


@pytest.fixture(scope="module")
def stage_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("export")
    cfg = root / "tiny.yaml"
    cfg.write_text(yaml.safe_dump(TINY))
    assert curriculum([str(cfg), "--runs-dir", str(root / "runs"), "--no-progress"]) == 0
    return root / "runs" / "tiny" / "base"


@pytest.mark.parametrize("suffix", [".onnx", ".pt"])
def test_exported_actions_equal_checkpoint(stage_dir, tmp_path, suffix, recorded_states):
    out = tmp_path / f"policy{suffix}"
    assert export_main([str(stage_dir), "-o", str(out)]) == 0
    meta = json.loads((tmp_path / f"policy{suffix}.json").read_text())
    assert meta["input"]["shape"] == ["batch", 46] and meta["output"]["shape"] == ["batch", 8]
    assert meta["control"]["policy_rate_hz"] == 250 and meta["control"]["kv"] == [8.0, 7.0, 6.0, 4.0, 2.0, 0.5, 0.1]
    assert meta["env"] == "PandaGraspCube" and meta["env_options"]["joint_noise"] == 0.02
    states = recorded_states
    reference = CheckpointPolicy(stage_dir)
    expected = np.array([reference(s) for s in states])
    exported = ExportedPolicy(out)
    batched = exported.act_batch(states)
    assert batched.shape == (len(states), 8)
    np.testing.assert_allclose(batched, expected, atol=1e-5, rtol=0)
    assert np.abs(expected).max() <= 1.0 and np.ptp(expected, axis=0).max() > 1e-3  # not a constant policy


def test_evaluate_exported_matches_checkpoint(stage_dir, tmp_path):
    out = tmp_path / "not" / "made" / "yet" / "policy.onnx"  # export makes the folder, as evaluate and video do
    assert export_main([str(stage_dir), "-o", str(out)]) == 0
    a = evaluate(str(stage_dir), episodes=3, seed=11, workers=1)
    b = evaluate(str(out), episodes=3, seed=11, workers=1)
    assert b["env"] == a["env"]
    assert [e["success"] for e in a["per_episode"]] == [e["success"] for e in b["per_episode"]]
    np.testing.assert_allclose([e["return"] for e in b["per_episode"]], [e["return"] for e in a["per_episode"]], atol=1e-3)
    assert isinstance(load(str(out)), ExportedPolicy)


def test_export_bad_input_is_one_line_and_writes_nothing(stage_dir, tmp_path, capsys):
    assert export_main([str(stage_dir), "-o", str(tmp_path / "policy.h5")]) == 2
    assert "unknown suffix" in capsys.readouterr().err
    blocker = tmp_path / "blocker"
    blocker.write_text("a file, not a folder")
    with pytest.raises(SystemExit) as exit_info:  # refused when the arguments are parsed
        export_main([str(stage_dir), "-o", str(blocker / "policy.onnx")])
    assert exit_info.value.code == 2
    assert "is a file, not a folder" in capsys.readouterr().err
    with pytest.raises(ExportError, match="is a file, not a folder"):  # and by the function itself
        export(stage_dir, blocker / "policy.onnx")
    assert export_main([str(tmp_path / "no_stage"), "-o", str(tmp_path / "unmade" / "policy.onnx")]) == 2
    assert not (tmp_path / "unmade").exists()  # a checkpoint that fails to load leaves no empty folder
    assert "no such file or folder" in capsys.readouterr().err
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        import os

        if not os.access(locked, os.W_OK):  # root can write anywhere: nothing to check then
            assert export_main([str(stage_dir), "-o", str(locked / "policy.onnx")]) == 2
            assert "not writable" in capsys.readouterr().err
    finally:
        locked.chmod(0o700)
    bare = tmp_path / "bare"
    bare.mkdir()
    (bare / "stage.yaml").write_text((stage_dir / "stage.yaml").read_text())
    (bare / "final").mkdir()
    (bare / "final" / "model.zip").write_bytes((stage_dir / "final" / "model.zip").read_bytes())
    assert export_main([str(bare), "-o", str(tmp_path / "policy.onnx")]) == 2
    err = capsys.readouterr().err
    assert "vecnormalize.pkl" in err and len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bare", "blocker", "locked"]


def test_video_of_an_exported_policy(stage_dir, tmp_path, offscreen_gl):
    import imageio.v3 as iio

    from rs_panda_grasp.video import record

    out = tmp_path / "policy.pt"
    assert export_main([str(stage_dir), "-o", str(out)]) == 0
    policy = load(str(out))
    result = record(policy.env_name, policy, tmp_path / "exported.mp4", policy.env_options, width=96, height=64, frame_skip=10)
    frames = iio.imread(tmp_path / "exported.mp4")
    assert result["frames"] == frames.shape[0] == 40 // 10 + 1 and frames.std() > 5


def test_metadata_lets_a_robot_side_controller_rebuild_the_state(stage_dir, tmp_path):
    """From the JSON alone: the grip site's pose follows from link 7's (as a robot's forward kinematics gives it)
    and gives the state's eef_pos and eef_quat; every block is described; limits and clip are the model's."""
    import mujoco

    from rs_panda_grasp.gym_env import make_task
    from rs_panda_grasp.tasks.state import STATE_LAYOUT

    out = tmp_path / "policy.onnx"
    assert export_main([str(stage_dir), "-o", str(out)]) == 0
    meta = json.loads((tmp_path / "policy.onnx.json").read_text())
    assert meta["format_version"] == 2 and meta["input"]["clip"] == 10.0
    assert list(meta["input"]["blocks"]) == list(STATE_LAYOUT) and all(b["unit"] for b in meta["input"]["blocks"].values())
    assert meta["frames"]["robot_base_position_m"] == [-0.5, 0.0, 0.912] and meta["frames"]["table_top_z_m"] == 0.8
    assert meta["joint_limits_rad"][3] == [-3.0718, -0.0698] and meta["start"]["joint_noise"] == 0.02
    assert meta["control"]["torque_clip"][6] == [-12.0, 12.0] and len(meta["control"]["armature"]) == 7
    site = meta["frames"]["grip_site_in_link7"]
    env = make_task("PandaGraspCube", {"joint_noise": 0.02, "horizon": 40})
    try:
        env.reset()
        rng = np.random.default_rng(0)
        for _ in range(5):
            env.step(np.concatenate([rng.uniform(-1, 1, 7), [0.0]]))
        model, data = env.sim.model._model, env.sim.data._data
        link7 = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "robot0_link7")
        r7 = data.xmat[link7].reshape(3, 3)
        x, y, z, w = site["quaternion_xyzw"]
        r_site = np.zeros(9)
        mujoco.mju_quat2Mat(r_site, np.array([w, x, y, z]))
        pos = data.xpos[link7] + r7 @ np.array(site["position_m"])
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, (r7 @ r_site.reshape(3, 3)).reshape(-1))  # the sign rule the JSON names
        state = env.state_vector()
        eef, eef_quat = STATE_LAYOUT["eef_pos"], STATE_LAYOUT["eef_quat"]
        np.testing.assert_allclose(pos, state[eef], atol=2e-6)
        np.testing.assert_allclose([*quat[1:], quat[0]], state[eef_quat], atol=2e-5)
    finally:
        env.close()
