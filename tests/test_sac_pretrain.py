"""SAC from demonstrations (training/pretrain_sac.py): the actor cloned, the buffer filled, the critics warmed."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch as th
import yaml
from dagger_interrupt import stop_after_round

from rs_panda_grasp.config import ConfigError, make_stage
from rs_panda_grasp.curriculum import main as curriculum
from rs_panda_grasp.train import build_model, evaluate, make_vec_env
from rs_panda_grasp.training.sac_sbx import learned_arrays, sbx_available

BACKENDS = ["sb3", pytest.param("sbx", marks=pytest.mark.skipif(not sbx_available(), reason="sbx-rl not installed"))]
HORIZON = 80


def _sac_stage(backend: str, **pretrain):
    return make_stage({
        "algo": "sac", "n_envs": 2, "env_options": {"horizon": HORIZON, "object_xy_range": [0.02, 0.02]},
        "policy": {"pi": [64, 64], "qf": [64, 64]},
        "sac": {"backend": backend, "buffer_size": 4000, "learning_starts": 0, "batch_size": 64},
        "pretrain": {"rounds": 2, "episodes_per_round": 3, "epochs": 40, "log_std": -2.0, **pretrain},
    })


def _actor_weights(model) -> dict[str, np.ndarray]:
    if hasattr(model, "actor") and isinstance(model.actor, th.nn.Module):
        return {k: v.detach().numpy().copy() for k, v in model.actor.state_dict().items()}
    return {k: v for k, v in learned_arrays(model).items() if k.startswith("actor")}


def _critic_weights(model) -> dict[str, np.ndarray]:
    if hasattr(model, "critic") and isinstance(model.critic, th.nn.Module):
        return {k: v.detach().numpy().copy() for k, v in model.critic.state_dict().items()}
    return {k: v for k, v in learned_arrays(model).items() if k.startswith("qf[")}


@pytest.mark.parametrize("backend", BACKENDS)
def test_sac_pretraining_clones_the_teacher_fills_the_buffer_and_sets_the_noise(backend):
    from rs_panda_grasp.training.pretrain_sac import pretrain_sac

    stage = _sac_stage(backend)
    venv = make_vec_env(stage)
    model, vecnorm = build_model(stage, venv)
    before = evaluate(model, vecnorm, stage.config, 2, seed=99)["mean_return"]
    result = pretrain_sac(model, vecnorm, stage, log=lambda _: None)
    assert result.episodes == 6 and [r["actor"] for r in result.rounds] == ["untrained policy (deterministic)", "script", "policy (sampled)"]
    assert result.rounds[-1]["actor_loss"] < 0.3  # pre-tanh mean and log std follow the labels
    assert result.value_loss is None  # no critic updates asked for
    # every demonstrated transition is in the buffer, raw (VecNormalize normalises when SAC samples)
    buffer = model.replay_buffer
    assert buffer.size() * 2 == 6 * HORIZON
    obs = buffer.observations[: buffer.size()].reshape(-1, buffer.obs_shape[0])
    # raw: their mean is the statistics pretraining set from them (normalised ones would average ~0)
    assert np.sum(vecnorm.obs_rms.var > 1e-12) > 30
    np.testing.assert_allclose(obs.mean(axis=0), vecnorm.obs_rms.mean, rtol=1e-4, atol=1e-6)
    rewards = buffer.rewards[: buffer.size()].reshape(-1)
    assert rewards.min() > 0.0 and rewards.std() > 0.0  # the task's own reward terms, not zeros
    # the next observation of a step is the observation of the one after it
    nxt = buffer.next_observations[: buffer.size()].reshape(-1, buffer.obs_shape[0])
    np.testing.assert_array_equal(nxt[: HORIZON - 1], obs[1:HORIZON])
    normed = vecnorm.normalize_obs(obs[:50].astype(np.float32))
    a = [model.predict(normed, deterministic=False)[0] for _ in range(2)]
    assert 0.01 < np.abs(a[0] - a[1]).mean() < 0.5  # it samples, with the small noise of exp(-2), not SAC's initial std 1
    after = evaluate(model, vecnorm, stage.config, 2, seed=99)["mean_return"]
    venv.close()
    assert after > before  # the clone approaches the cube; the untrained actor does not


@pytest.mark.parametrize("backend", BACKENDS)
def test_critic_warm_up_moves_the_critics_and_leaves_the_actor_and_entropy_coefficient(backend):
    from rs_panda_grasp.training.pretrain_sac import pretrain_sac

    stage = _sac_stage(backend, rounds=1, episodes_per_round=2, epochs=2, critic_updates=30)
    venv = make_vec_env(stage)
    model, vecnorm = build_model(stage, venv)
    seen: dict[str, dict[str, np.ndarray]] = {}
    import rs_panda_grasp.training.pretrain_sac as module

    warm = module.warm_critics

    def watched(m, updates):
        seen["actor"], seen["critic"] = _actor_weights(m), _critic_weights(m)
        seen["ent"] = {k: v for k, v in learned_arrays(m).items() if k.startswith("ent")} if backend == "sbx" else {"log": m.log_ent_coef.detach().numpy().copy()}
        return warm(m, updates)

    module.warm_critics = watched
    try:
        result = pretrain_sac(model, vecnorm, stage, log=lambda _: None)
    finally:
        module.warm_critics = warm
    venv.close()
    assert result.value_loss is not None and np.isfinite(result.value_loss)
    for k, v in _actor_weights(model).items():
        np.testing.assert_array_equal(v, seen["actor"][k], err_msg=k)
    ent = {k: v for k, v in learned_arrays(model).items() if k.startswith("ent")} if backend == "sbx" else {"log": model.log_ent_coef.detach().numpy()}
    for k, v in ent.items():
        np.testing.assert_array_equal(v, seen["ent"][k])
    moved = [k for k, v in _critic_weights(model).items() if not np.array_equal(v, seen["critic"][k])]
    assert moved  # the critics learned


def test_a_sac_stage_with_pretraining_trains_end_to_end_and_keeps_one_buffer(tmp_path):
    cfg = {
        "run": "sacdemo",
        "defaults": {"algo": "sac", "env_options": {"horizon": 40}, "n_envs": 2, "checkpoint_every": 1000, "log_every": 40,
                     "eval_episodes": 1, "normalize": {"update": False}, "policy": {"pi": [32, 32], "qf": [32, 32]},
                     "sac": {"buffer_size": 1000, "learning_starts": 10000, "batch_size": 32}},  # no update in either stage
        "stages": [{"name": "base", "timesteps": 80, "pretrain": {"rounds": 2, "episodes_per_round": 2, "epochs": 60, "critic_updates": 5,
                                                                  "log_std": -3.0}},
                   # warm-started, before its learning_starts: the actor acts (SB3 alone would act at random), nothing updates
                   {"name": "tuned", "start_from": "base", "timesteps": 80}],
    }
    path = tmp_path / "sacdemo.yaml"
    path.write_text(yaml.safe_dump(cfg))
    runs = tmp_path / "runs"
    assert curriculum([str(path), "--runs-dir", str(runs), "--no-progress"]) == 0
    stage_dir = runs / "sacdemo" / "base"
    record = json.loads((stage_dir / "pretrain.json").read_text())
    assert [r["actor"] for r in record["rounds"]][1:] == ["script", "policy (sampled)"] and record["value_loss"] is not None
    assert (stage_dir / "final" / "model.zip").is_file()
    # step_0, the clone, is saved with the demonstrations' buffer: a run stopped before its first
    # checkpoint resumes from it without collecting them again (later checkpoints take the buffer over)
    assert sorted(p.name for p in (stage_dir / "checkpoints").iterdir()) == ["step_0"]
    assert (stage_dir / "checkpoints" / "step_0" / "replay_buffer.pkl").is_file()
    from stable_baselines3 import SAC
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from rs_panda_grasp.gym_env import GraspGymEnv

    tuned = runs / "sacdemo" / "tuned" / "final"
    venv = VecNormalize.load(str(tuned / "vecnormalize.pkl"), DummyVecEnv([lambda: GraspGymEnv(horizon=40)]))
    model = SAC.load(str(tuned / "model.zip"), env=venv)
    model.load_replay_buffer(str(tuned / "replay_buffer.pkl"))
    buffer = model.replay_buffer
    obs = buffer.observations[: buffer.size()].reshape(-1, buffer.obs_shape[0])
    taken = buffer.actions[: buffer.size()].reshape(-1, 8)
    mean = model.predict(venv.normalize_obs(obs.astype(np.float32)), deterministic=True)[0]
    assert model._n_updates == 0 and len(taken) == 80
    assert np.abs(taken - mean).mean() < 0.2  # the clone's mean with its small noise (the base's), not uniform actions
    venv.close()


def test_sac_pretraining_refuses_workers_and_a_buffer_too_small_and_ppo_refuses_critic_updates(tmp_path):
    from rs_panda_grasp.training.config import load_config

    def load(stage: dict):
        path = tmp_path / "c.yaml"
        path.write_text(yaml.safe_dump({"run": "c", "stages": [{"name": "base", "timesteps": 100, **stage}]}))
        return load_config(path, check_envs=False)

    with pytest.raises(ConfigError, match=r"stages\[0\]\.pretrain\.workers: more than 1 is for PPO stages"):
        load({"algo": "sac", "pretrain": {"rounds": 1, "workers": 2}})
    with pytest.raises(ConfigError, match=r"stages\[0\]\.sac\.buffer_size: 100,000 cannot hold pretraining's 240,000 transitions"):
        load({"algo": "sac", "pretrain": {"rounds": 4, "episodes_per_round": 100}})
    assert load({"algo": "sac", "sac": {"buffer_size": 240000}, "pretrain": {"rounds": 4, "episodes_per_round": 100}})
    with pytest.raises(ConfigError, match=r"stages\[0\]\.pretrain\.critic_updates: SAC stages only"):
        load({"pretrain": {"rounds": 1, "critic_updates": 10}})
    # the experiment's config (docs/results/sac_demonstrations/) is valid as recorded
    recorded = load_config(Path(__file__).resolve().parents[1] / "docs/results/sac_demonstrations/config.yaml").stages[0]
    assert recorded.algo == "sac" and recorded.section("pretrain").critic_updates == 20000



@pytest.mark.parametrize("backend", BACKENDS)
def test_sac_dagger_interrupted_after_a_round_resumes_to_the_same_actor_buffer_and_critics(tmp_path, backend):
    """Every round is saved, episodes whole: stopped after round 1 and called again, SAC's pretraining runs
    round 2 only and ends with the actor, replay buffer, critics, statistics and records of a run never stopped."""
    from rs_panda_grasp.training.pretrain_sac import pretrain_sac

    def run(folder, log):
        stage = _sac_stage(backend, rounds=3, episodes_per_round=2, epochs=3, critic_updates=20)
        venv = make_vec_env(stage)
        try:
            model, vecnorm = build_model(stage, venv)
            result = pretrain_sac(model, vecnorm, stage, log=log, rounds_folder=folder)
            buffer = model.replay_buffer
            stored = {k: getattr(buffer, k)[: buffer.size()].copy() for k in ("observations", "actions", "rewards", "next_observations", "dones")}
            return result, _actor_weights(model), _critic_weights(model), vecnorm.obs_rms.mean.copy(), stored
        finally:
            venv.close()

    whole = run(None, lambda _: None)

    folder = tmp_path / "pretrain_rounds"
    assert stop_after_round(run, folder) == ["round_1"]
    lines = []
    resumed = run(folder, lines.append)
    assert lines[0] == f"  pretrain: resuming after round 1 of 3 ({folder})"
    assert [line.split(":")[0] for line in lines[1:]] == ["  pretrain round 2", "  pretrain"]  # then the buffer line
    assert resumed[0].rounds == whole[0].rounds and resumed[0].env_steps == whole[0].env_steps
    assert resumed[0].episodes == whole[0].episodes == 6 and resumed[0].value_loss == whole[0].value_loss
    for got, want in zip(resumed[1:3], whole[1:3]):
        assert got.keys() == want.keys() and all(np.array_equal(got[k], want[k]) for k in want)
    np.testing.assert_array_equal(resumed[3], whole[3])
    for k, v in whole[4].items():
        np.testing.assert_array_equal(resumed[4][k], v, err_msg=k)


def test_a_ppo_round_is_not_read_as_a_sac_one(tmp_path):
    from rs_panda_grasp.training.dagger_checkpoint import DaggerRoundError, load_sac_round

    saved = tmp_path / "pretrain_rounds" / "round_0"
    saved.mkdir(parents=True)
    (saved / "progress.json").write_text(json.dumps({"algorithm": "ppo", "next_round": 1}))
    with pytest.raises(DaggerRoundError, match="saved by a ppo stage's DAgger, this stage is sac"):
        load_sac_round(tmp_path / "pretrain_rounds", lambda _: None, None, np.random.default_rng(0))


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_cloned_sac_actor_acts_before_learning_starts_and_the_updates_still_wait(backend, tmp_path):
    """SB3 and SBX act uniformly at random until learning_starts; a cloned (or warm-started) actor must act
    instead, or its first learning_starts steps fill the buffer with noise. A checkpoint leaves the override out."""
    from rs_panda_grasp.training.checkpoints import Checkpoint, save_checkpoint
    from rs_panda_grasp.training.models import act_from_the_first_step, resume_model
    from rs_panda_grasp.training.pretrain_sac import pretrain_sac

    stage = _sac_stage(backend, rounds=1, episodes_per_round=2, epochs=40)
    stage.algo_params["learning_starts"] = 10_000
    venv = make_vec_env(stage)
    try:
        model, vecnorm = build_model(stage, venv)
        model.learning_starts = 10_000
        pretrain_sac(model, vecnorm, stage, log=lambda _: None)
        demonstrations = model.replay_buffer.size()
        act_from_the_first_step(model)
        model.learn(200, reset_num_timesteps=False)
        buffer = model.replay_buffer
        new = slice(demonstrations, buffer.size())
        obs = buffer.observations[new].reshape(-1, buffer.obs_shape[0])
        taken = buffer.actions[new].reshape(-1, buffer.action_space.shape[0])
        mean = model.predict(vecnorm.normalize_obs(obs.astype(np.float32)), deterministic=True)[0]
        assert len(taken) == 200
        assert np.abs(taken - mean).mean() < 0.2  # the actor's mean plus its exp(-2) noise, not U(-1, 1) (~0.6 away)
        assert model._n_updates == 0  # still before learning_starts
        ck = tmp_path / "ck"
        save_checkpoint(model, vecnorm, ck, 1.0, False)
        saved = Checkpoint(ck, ck / "model.zip", ck / "vecnormalize.pkl", stage.config, model.num_timesteps, 1.0)
        with pytest.warns(UserWarning, match="refilling the buffer"):
            loaded, _ = resume_model(stage, venv, saved)
        assert "_sample_action" not in vars(loaded) and loaded.num_timesteps == model.num_timesteps
    finally:
        venv.close()
