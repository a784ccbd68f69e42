"""SAC on the SBX backend (``sac.backend: sbx``): a stage trains, checkpoints, resumes, warm-starts,
evaluates and exports like an SB3 one. setup.sh installs the ``sbx`` extra, so these run in CI."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
import yaml

from rs_panda_grasp.training.sac_sbx import sbx_available

pytestmark = pytest.mark.skipif(not sbx_available(), reason="sbx-rl not installed (pip install -e '.[sbx]'; setup.sh does)")

SBX_RUN = {
    "run": "sbx",
    "defaults": {
        "algo": "sac",
        "env_options": {"horizon": 50, "object_xy_range": [0.03, 0.03], "joint_noise": 0.02},
        "n_envs": 2,
        "checkpoint_every": 100,
        "log_every": 100,
        "eval_episodes": 1,
        "sac": {"backend": "sbx", "learning_starts": 100, "batch_size": 64, "buffer_size": 1000},
    },
    "stages": [{"name": "base", "timesteps": 300}, {"name": "tuned", "start_from": "base", "timesteps": 100}],
}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    from rs_panda_grasp.curriculum import main

    root = tmp_path_factory.mktemp("sbx")
    cfg = root / "sbx.yaml"
    cfg.write_text(yaml.safe_dump(SBX_RUN))
    assert main([str(cfg), "--runs-dir", str(root / "runs"), "--no-progress"]) == 0
    return cfg, root / "runs" / "sbx"


def arrays_equal(a: dict, b: dict) -> None:
    assert a.keys() == b.keys() and a
    for key, value in a.items():
        np.testing.assert_array_equal(value, b[key], err_msg=key)


def optimizer_leaves(model) -> list[np.ndarray]:
    import jax

    states = (model.policy.actor_state.opt_state, model.policy.qf_state.opt_state, model.ent_coef_state.opt_state)
    return [np.asarray(x) for x in jax.tree_util.tree_leaves(states)]


def test_sbx_stage_writes_sb3_style_checkpoints_and_evaluates(run):
    import sbx

    from rs_panda_grasp.training.checkpoints import load_policy

    _, runs = run
    stage = runs / "base"
    assert yaml.safe_load((stage / "stage.yaml").read_text())["sac"]["backend"] == "sbx"
    steps = sorted(p.name for p in (stage / "checkpoints").glob("step_*"))
    assert steps == ["step_100", "step_200"]
    assert sorted(p.parent.name for p in (stage / "checkpoints").glob("step_*/replay_buffer.pkl")) == ["step_200"]
    assert (stage / "final" / "replay_buffer.pkl").is_file() and (stage / "DONE").is_file()
    result = json.loads((stage / "eval.json").read_text())
    assert result["episodes"] == 1 and result["num_timesteps"] == 300
    model, vecnorm, _ = load_policy(stage)
    assert isinstance(model, sbx.SAC) and model.num_timesteps == 300 and vecnorm is not None and not vecnorm.training
    assert model.policy.net_arch_pi == [64, 64] and model.policy.net_arch_qf == [128, 128]
    assert model._n_updates > 0  # it learned: updates ran after learning_starts
    with open(stage / "progress.csv") as fh:
        assert len(fh.read().splitlines()) >= 2
    from rs_panda_grasp.evaluate import evaluate

    one = evaluate(str(stage), episodes=2, seed=11, workers=1)  # the evaluation CLI's path (CheckpointPolicy)
    two = evaluate(str(stage), episodes=2, seed=11, workers=2)  # forkserver workers load JAX themselves
    assert [e["seed"] for e in one["per_episode"]] == [11, 12] and one["per_episode"] == two["per_episode"]


def test_sbx_resume_restores_weights_optimizers_and_buffer_then_finishes(run, tmp_path):
    from rs_panda_grasp.config import load_config
    from rs_panda_grasp.curriculum import main
    from rs_panda_grasp.train import make_vec_env, resolve_checkpoint, resume_model
    from rs_panda_grasp.training.sac_sbx import learned_arrays, load_sbx

    cfg, runs = run
    copy = tmp_path / "runs" / "sbx"
    shutil.copytree(runs, copy)
    stage_dir = copy / "base"
    for done in ("final", "DONE", "eval.json"):  # as if killed after step_200
        path = stage_dir / done
        shutil.rmtree(path) if path.is_dir() else path.unlink()
    shutil.rmtree(copy / "tuned")
    latest = stage_dir / "checkpoints" / "step_200"
    saved = load_sbx(latest / "model.zip")
    stage = load_config(cfg).stages[0]
    venv = make_vec_env(stage)
    try:
        resumed, _ = resume_model(stage, venv, resolve_checkpoint(latest))
    finally:
        venv.close()
    assert resumed.num_timesteps == 200
    arrays_equal(learned_arrays(resumed), learned_arrays(saved))
    for a, b in zip(optimizer_leaves(resumed), optimizer_leaves(saved), strict=True):
        np.testing.assert_array_equal(a, b)
    assert resumed.replay_buffer.pos == 100 and np.abs(resumed.replay_buffer.observations[:100]).sum() > 0  # the buffer itself

    assert main([str(cfg), "--runs-dir", str(tmp_path / "runs"), "--no-progress"]) == 0
    assert json.loads((stage_dir / "eval.json").read_text())["num_timesteps"] == 300
    assert (stage_dir / "DONE").is_file() and (copy / "tuned" / "DONE").is_file()


def test_sbx_resume_without_buffer_refills_it_before_updating(run, tmp_path):
    from rs_panda_grasp.config import load_config
    from rs_panda_grasp.train import make_vec_env, resolve_checkpoint, resume_model

    cfg, runs = run
    shutil.copytree(runs / "base", tmp_path / "base")
    latest = tmp_path / "base" / "checkpoints" / "step_200"
    (latest / "replay_buffer.pkl").unlink()  # as shipped: weights without the buffer
    stage = load_config(cfg).stages[0]
    venv = make_vec_env(stage)
    try:
        with pytest.warns(UserWarning, match="refilling the buffer with 100 steps"):
            resumed, _ = resume_model(stage, venv, resolve_checkpoint(latest))
        assert resumed.replay_buffer.pos == 0 and resumed.learning_starts == 300
        updates = resumed._n_updates
        resumed.learn(total_timesteps=60, reset_num_timesteps=False)
        assert resumed._n_updates == updates  # 60 of the 100 refill steps: still collecting
        assert resumed.replay_buffer.pos * resumed.n_envs == 60  # one row per step of all envs
    finally:
        venv.close()


def test_sbx_warm_start_carries_learned_state_not_hyperparameters(run):
    from rs_panda_grasp.config import load_config
    from rs_panda_grasp.train import build_model, make_vec_env, resolve_checkpoint
    from rs_panda_grasp.training.sac_sbx import learned_arrays, load_sbx

    cfg, runs = run
    base = load_sbx(runs / "base" / "final" / "model.zip")
    tuned_stage = load_config(cfg).stages[1]
    venv = make_vec_env(tuned_stage)
    try:
        tuned, _ = build_model(tuned_stage, venv, resolve_checkpoint(runs / "base"))
    finally:
        venv.close()
    arrays_equal(learned_arrays(tuned), learned_arrays(base))
    for a, b in zip(optimizer_leaves(tuned), optimizer_leaves(base), strict=True):
        np.testing.assert_array_equal(a, b)
    assert tuned.num_timesteps == 0
    assert json.loads((runs / "tuned" / "eval.json").read_text())["episodes"] == 1


@pytest.mark.parametrize("suffix", [".onnx", ".pt"])
def test_sbx_export_acts_as_the_checkpoint(run, tmp_path, suffix, recorded_states):
    from rs_panda_grasp.export import ExportedPolicy
    from rs_panda_grasp.export import main as export_main
    from rs_panda_grasp.policies import CheckpointPolicy

    _, runs = run
    stage = runs / "base"
    out = tmp_path / f"policy{suffix}"
    assert export_main([str(stage), "-o", str(out)]) == 0
    assert json.loads((tmp_path / f"policy{suffix}.json").read_text())["algo"] == "sac"
    states = recorded_states
    reference = CheckpointPolicy(stage)
    expected = np.array([reference(s) for s in states])
    batched = ExportedPolicy(out).act_batch(states)
    assert batched.shape == (len(states), 8)
    np.testing.assert_allclose(batched, expected, atol=1e-5, rtol=0)
    assert np.abs(expected).max() <= 1.0 and np.ptp(expected, axis=0).max() > 1e-3  # not a constant policy


def test_backends_do_not_mix_and_sbx_needs_target_interval_1(run, tmp_path):
    from rs_panda_grasp.config import ConfigError, load_config

    _, runs = run

    def config_with(**stage):
        path = tmp_path / f"c{len(list(tmp_path.iterdir()))}.yaml"
        path.write_text(yaml.safe_dump({"run": "x", "stages": [{"name": "a", "algo": "sac", "timesteps": 10, **stage}]}))
        return path

    with pytest.raises(ConfigError, match="sac on sbx, this stage uses sac.backend sb3"):
        load_config(config_with(start_from=str(runs / "base")))
    with pytest.raises(ConfigError, match="target_update_interval"):
        load_config(config_with(sac={"backend": "sbx", "target_update_interval": 2}))
    with pytest.raises(ConfigError, match="backend"):
        load_config(config_with(sac={"backend": "jax"}))


def test_every_validated_activation_builds_on_both_backends():
    """One table (training/algorithms.py) names each activation for torch and for flax: every name the
    config accepts gives a torch module and a flax function, and the two compute the same function."""
    import dataclasses

    import jax.numpy as jnp
    import torch as th

    from rs_panda_grasp.training.algorithms import ACTIVATION_NAMES, ACTIVATIONS, activation_class, flax_activation
    from rs_panda_grasp.training.sections import PolicySection

    check = next(f for f in dataclasses.fields(PolicySection) if f.name == "activation").metadata["check"]
    assert set(ACTIVATIONS) == set(ACTIVATION_NAMES)
    assert check("no_such_activation") is not None
    x = np.linspace(-3.0, 3.0, 13, dtype=np.float32)
    for name in ACTIVATION_NAMES:
        assert check(name) is None, name
        module = activation_class(name)()
        assert isinstance(module, th.nn.Module), name
        with th.no_grad():
            torch_y = module(th.from_numpy(x)).numpy()
        flax_y = np.asarray(flax_activation(name)(jnp.asarray(x)))
        np.testing.assert_allclose(flax_y, torch_y, rtol=1e-6, atol=1e-6, err_msg=name)


def test_sac_backend_choices_and_rule_are_defined_once():
    import dataclasses

    from rs_panda_grasp.training.algorithms import SAC_BACKENDS, is_sbx_model, sac_backend, uses_sbx
    from rs_panda_grasp.training.sections import SACSection

    check = next(f for f in dataclasses.fields(SACSection) if f.name == "backend").metadata["check"]
    assert all(check(b) is None for b in SAC_BACKENDS) and check("jax") is not None
    assert sac_backend({"algo": "ppo"}) is None
    assert sac_backend({"algo": "sac"}) == sac_backend({"algo": "sac", "sac": None}) == "sb3"  # stage.yaml from before the key
    assert uses_sbx({"algo": "sac", "sac": {"backend": "sbx"}}) and not uses_sbx({"algo": "ppo", "sac": {"backend": "sbx"}})
    assert not is_sbx_model(object())
