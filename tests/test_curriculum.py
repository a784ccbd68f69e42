"""The curriculum runner end to end on tiny stages: outputs, warm start, skip, resume after kill -9
and Ctrl-C (weights, optimizer, statistics, SAC's replay buffer), the scripted-start schedule, NaN."""

from __future__ import annotations

import copy
import csv
import json
import math
import os
import pickle
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch as th
import yaml
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.save_util import load_from_zip_file

import rs_panda_grasp.training.models as train_module
from rs_panda_grasp.config import ConfigError, load_config, make_stage
from rs_panda_grasp.curriculum import main
from rs_panda_grasp.gym_env import GraspGymEnv
from rs_panda_grasp.train import (
    CSV_COLUMNS,
    CheckpointError,
    TanhGaussianActorCriticPolicy,
    build_model,
    load_policy,
    make_vec_env,
    resolve_checkpoint,
    scripted_start_probability,
    train_until_final,
)

TINY = {
    "run": "tiny",
    "defaults": {
        "env_options": {"horizon": 50},
        "n_envs": 2,
        "ppo": {"rollout_steps": 100, "batch_size": 50, "n_epochs": 2},
        "checkpoint_every": 100,
        "log_every": 100,
        "eval_episodes": 2,
    },
    "stages": [
        {"name": "base", "timesteps": 300},
        {"name": "penalised", "start_from": "base", "timesteps": 200, "seed": 3,
         "env_options": {"reward": {"joint_limits": 1.0, "smoothness": 1.0}}},
    ],
}


def write_config(folder: Path, config: dict) -> Path:
    path = folder / f"{config['run']}.yaml"
    path.write_text(yaml.safe_dump(config))
    return path


def assert_same(a, b, where: str = "") -> None:
    """Nested state (state dicts, optimizer states, lists, numbers) equal exactly, tensors bit for bit."""
    if isinstance(a, th.Tensor):
        assert isinstance(b, th.Tensor) and a.shape == b.shape and th.equal(a.cpu(), b.cpu()), where
    elif isinstance(a, np.ndarray):
        assert np.array_equal(a, b), where
    elif isinstance(a, dict):
        assert set(a) == set(b), f"{where}: keys {sorted(map(str, a))} != {sorted(map(str, b))}"
        for key in a:
            assert_same(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{where}[{i}]")
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


def snapshot(model) -> dict:
    """What a resumed model must carry, copied: every saved state dict (policy and value or Q networks,
    each optimizer with its moments), learned variables (SAC's log_ent_coef), the step count, the
    VecNormalize statistics and (SAC) the replay buffer."""
    vecnorm = model.get_vec_normalize_env()
    state = {
        "params": copy.deepcopy(model.get_parameters()),
        "num_timesteps": model.num_timesteps,
        "obs_rms": (vecnorm.obs_rms.mean.copy(), vecnorm.obs_rms.var.copy(), vecnorm.obs_rms.count),
        "ret_rms": (vecnorm.ret_rms.mean.copy(), vecnorm.ret_rms.var.copy(), vecnorm.ret_rms.count),
    }
    if hasattr(model, "log_ent_coef"):
        state["log_ent_coef"] = model.log_ent_coef.detach().clone()
    if getattr(model, "replay_buffer", None) is not None:
        state["replay_buffer"] = copy.deepcopy(model.replay_buffer)
    return state


def assert_resumed_from(state: dict, checkpoint: Path) -> None:
    """The snapshot of a resumed model equals what ``checkpoint``'s files hold, read independently."""
    _, params, variables = load_from_zip_file(checkpoint / "model.zip")
    assert_same(state["params"], params, "model.zip")
    for name, optimizer in params.items():
        if name.endswith("optimizer"):
            assert optimizer["state"], f"{name}: no moments saved"  # Adam's exp_avg, exp_avg_sq, step
    assert state["num_timesteps"] == json.loads((checkpoint / "checkpoint.json").read_text())["num_timesteps"]
    with open(checkpoint / "vecnormalize.pkl", "rb") as fh:
        saved = pickle.load(fh)
    assert saved.obs_rms.count > 0
    assert_same(state["obs_rms"], (saved.obs_rms.mean, saved.obs_rms.var, saved.obs_rms.count), "obs_rms")
    assert_same(state["ret_rms"], (saved.ret_rms.mean, saved.ret_rms.var, saved.ret_rms.count), "ret_rms")
    if "log_ent_coef" in state:
        assert_same(state["log_ent_coef"], variables["log_ent_coef"], "log_ent_coef")
    if (checkpoint / "replay_buffer.pkl").is_file():
        with open(checkpoint / "replay_buffer.pkl", "rb") as fh:
            buffer = pickle.load(fh)
        resumed = state["replay_buffer"]
        assert buffer.pos > 0 or buffer.full
        assert (resumed.pos, resumed.full, resumed.buffer_size) == (buffer.pos, buffer.full, buffer.buffer_size)
        for field in ("observations", "next_observations", "actions", "rewards", "dones", "timeouts"):
            assert np.array_equal(getattr(resumed, field), getattr(buffer, field)), field


class StopAfterResume(Exception):
    """Raised by :func:`capture_learn` to end a rerun once its resumed state is recorded."""


@pytest.fixture
def capture_learn(monkeypatch):
    """Record the model's state each time ``learn`` starts (i.e. as resumed or built), optionally stop there."""
    seen: list[dict] = []

    def install(algorithm, stop: bool = False) -> list[dict]:
        real = algorithm.learn

        def learn(self, *args, **kwargs):
            seen.append(snapshot(self))
            if stop:
                raise StopAfterResume
            return real(self, *args, **kwargs)

        monkeypatch.setattr(algorithm, "learn", learn)
        return seen

    return install


def wait_for(predicate, proc: subprocess.Popen, what: str, timeout: float = 900.0) -> None:
    """Poll the files ``predicate`` looks at until it holds; fail if ``proc`` ends first.

    The bound is generous on purpose (a loaded 2-core machine runs these stages many times slower
    than an idle one): the test waits on what the run writes, never on a guess of how long it takes.
    """
    deadline = time.monotonic() + timeout
    while not predicate():
        if proc.poll() is not None:
            pytest.fail(f"the run ended (status {proc.returncode}) before {what}:\n{proc.communicate()[0]}")
        if time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"no {what} after {timeout:.0f} s:\n{proc.communicate()[0]}")
        time.sleep(0.05)


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("tiny")
    config = write_config(folder, TINY)
    assert main([str(config), "--runs-dir", str(folder / "runs"), "--no-progress"]) == 0
    return config, folder / "runs", folder / "runs" / "tiny"


def test_stage_outputs_layout(tiny_run):
    _, _, run = tiny_run
    for name, steps in (("base", 300), ("penalised", 200)):
        stage = run / name
        for rel in ("final/model.zip", "final/vecnormalize.pkl", "stage.yaml", "progress.csv", "eval.json", "DONE"):
            assert (stage / rel).is_file(), rel
        sessions = json.loads((stage / "environment.json").read_text())["sessions"]  # where it trained, once
        assert [s["from_step"] for s in sessions] == [0] and sessions[0]["packages"]["torch"] == th.__version__
        assert (stage / "checkpoints" / "step_100" / "model.zip").is_file()
        assert (stage / "checkpoints" / "step_100" / "vecnormalize.pkl").is_file()
        assert list((stage / "tensorboard").glob("events.out.tfevents.*"))
        assert not list(stage.rglob(".tmp-*"))
        cfg = yaml.safe_load((stage / "stage.yaml").read_text())
        assert cfg["env"] == "PandaGraspCube" and cfg["algo"] == "ppo" and cfg["env_options"]["horizon"] == 50
        with open(stage / "progress.csv") as fh:
            rows = list(csv.DictReader(fh))
        assert tuple(rows[0]) == CSV_COLUMNS
        assert [int(r["timesteps"]) for r in rows] == list(range(100, steps + 1, 100))
        assert all(float(r["mean_length"]) == 50 for r in rows)  # 2 envs x 50-step episodes per 100 steps
        assert all(0.0 <= float(r["success_rate"]) <= 1.0 for r in rows)
        assert float(rows[0]["term_reach_distance"]) > 0  # per-episode sums of the reward terms
        result = json.loads((stage / "eval.json").read_text())
        assert result["episodes"] == 2 and result["num_timesteps"] == steps
        assert len(result["per_episode"]) == 2 and all(e["length"] == 50 for e in result["per_episode"])
        assert np.isclose(result["mean_return"], np.mean([e["return"] for e in result["per_episode"]]))
    # The reward changes between stages: the penalties count in the second stage's returns.
    second = yaml.safe_load((run / "penalised" / "stage.yaml").read_text())
    assert second["env_options"]["reward"]["smoothness"] == 1.0 and second["index"] == 1
    with open(run / "penalised" / "progress.csv") as fh:
        row = next(csv.DictReader(fh))
    assert float(row["term_smoothness"]) < 0


def test_warm_start_begins_from_exactly_the_previous_weights(tiny_run):
    config, runs, run = tiny_run
    stage = load_config(config).stages[1]
    prev_model, prev_norm, _ = load_policy(run / "base")
    venv = make_vec_env(stage)
    try:
        model, vecnorm = build_model(stage, venv, resolve_checkpoint(run / "base" / "final"))
        scratch, _ = build_model(stage, venv, None)
    finally:
        venv.close()
    before, now = prev_model.policy.state_dict(), model.policy.state_dict()
    assert set(before) == set(now) and any(k.startswith("mlp_extractor.value_net") for k in now)
    for key in before:
        assert th.equal(before[key], now[key]), key
    assert any(not th.equal(before[k], v) for k, v in scratch.policy.state_dict().items())
    assert np.array_equal(vecnorm.obs_rms.mean, prev_norm.obs_rms.mean)
    assert np.array_equal(vecnorm.obs_rms.var, prev_norm.obs_rms.var) and vecnorm.obs_rms.count == prev_norm.obs_rms.count
    assert model.seed == 3 and model.num_timesteps == 0  # this stage's settings and its own step count
    # the optimizer's moments come along too (build_model's docstring): exactly base's saved Adam state
    _, saved, _ = load_from_zip_file(run / "base" / "final" / "model.zip")
    assert saved["policy.optimizer"]["state"] and not scratch.policy.optimizer.state_dict()["state"]
    assert_same(model.policy.optimizer.state_dict(), saved["policy.optimizer"], "policy.optimizer")
    # ...and the stage then trained on from there: its final weights moved away from them.
    after, _, _ = load_policy(run / "penalised")
    assert any(not th.equal(before[k], v) for k, v in after.policy.state_dict().items())


def test_warm_start_keeps_the_moments_but_learns_at_this_stages_rate(tiny_run):
    """Hyperparameters come from the new stage even though the optimizer state (with the old stage's
    learning rate in its param_groups) is loaded: SB3 sets each update's rate from the model's schedule."""
    config, _, run = tiny_run
    stage = load_config(config).stages[1]
    stage.config["ppo"]["learning_rate"] = 1.0e-5  # base learned at 3e-4
    venv = make_vec_env(stage)
    try:
        model, _ = build_model(stage, venv, resolve_checkpoint(run / "base" / "final"))
    finally:
        venv.close()
    _, saved, _ = load_from_zip_file(run / "base" / "final" / "model.zip")
    moments = copy.deepcopy(model.policy.optimizer.state_dict()["state"])
    assert_same(moments, saved["policy.optimizer"]["state"], "moments")
    from stable_baselines3.common.logger import Logger

    model.set_logger(Logger(folder=None, output_formats=[]))
    model._update_learning_rate(model.policy.optimizer)  # what PPO.train does first
    assert [g["lr"] for g in model.policy.optimizer.param_groups] == [1.0e-5]
    assert_same(model.policy.optimizer.state_dict()["state"], moments, "moments after the rate update")


def test_annealed_learning_rate_runs_from_its_start_to_its_final_value_and_is_saved_with_the_model(tmp_path):
    """ppo.learning_rate_final: each update's rate falls linearly with the steps done, the last update
    runs at the final rate, and the schedule is saved in model.zip, so a resume (PPO.load) continues it."""
    config = {**TINY, "run": "annealed", "stages": [
        {"name": "base", "timesteps": 300, "ppo": {"learning_rate": 3.0e-4, "learning_rate_final": 3.0e-5}}]}
    path = write_config(tmp_path, config)
    seen_rates: list[float] = []
    real_train = PPO.train

    def train(self):
        real_train(self)
        seen_rates.append(self.policy.optimizer.param_groups[0]["lr"])

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(PPO, "train", train)
        assert main([str(path), "--runs-dir", str(tmp_path / "runs"), "--no-progress"]) == 0
    # 3 rollouts of 100 steps over 300: after rollout k, progress_remaining = 1 - k / 3
    expected = [3.0e-4 + (k / 3) * (3.0e-5 - 3.0e-4) for k in (1, 2, 3)]
    assert seen_rates == pytest.approx(expected, rel=1e-9)
    model, _, _ = load_policy(tmp_path / "runs" / "annealed" / "base")
    assert model.lr_schedule(1.0) == pytest.approx(3.0e-4) and model.lr_schedule(-0.1) == pytest.approx(3.0e-5)
    constant = write_config(tmp_path, {**TINY, "run": "constant", "stages": [{"name": "base", "timesteps": 100}]})
    assert main([str(constant), "--runs-dir", str(tmp_path / "runs"), "--no-progress"]) == 0
    model, _, _ = load_policy(tmp_path / "runs" / "constant" / "base")
    assert model.lr_schedule(1.0) == model.lr_schedule(0.0) == pytest.approx(3.0e-4)  # the default: constant


def test_rerun_skips_finished_stages_and_refuses_changed_config(tiny_run, tmp_path, capsys):
    config, runs, run = tiny_run
    stamps = {p: p.stat().st_mtime_ns for p in run.rglob("*") if p.is_file()}
    assert main([str(config), "--runs-dir", str(runs), "--no-progress"]) == 0
    assert "base: PPO on PandaGraspCube, 300 steps: done, skipping" in capsys.readouterr().out
    assert {p: p.stat().st_mtime_ns for p in run.rglob("*") if p.is_file()} == stamps
    changed = yaml.safe_load(yaml.safe_dump(TINY))
    changed["stages"][1]["timesteps"] = 400
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(changed))
    assert main([str(path), "--runs-dir", str(runs), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"{path}: stages[1]: differs from") and "timesteps" in err
    # a stage left out by --stages is still checked when a stage run starts from it
    changed = yaml.safe_load(yaml.safe_dump(TINY))
    changed["stages"][0]["timesteps"] = 400
    path.write_text(yaml.safe_dump(changed))
    assert main([str(path), "--runs-dir", str(runs), "--no-progress", "--stages", "penalised"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"{path}: stages[0]: differs from") and "timesteps" in err
    # a change of the selection keys alone points to --reselect
    changed = yaml.safe_load(yaml.safe_dump(TINY))
    changed["stages"][1]["eval_episodes"] = 3
    path.write_text(yaml.safe_dump(changed))
    assert main([str(path), "--runs-dir", str(runs), "--no-progress"]) == 2
    assert "in eval_episodes; rerun with --reselect" in capsys.readouterr().err
    assert {p: p.stat().st_mtime_ns for p in run.rglob("*") if p.is_file()} == stamps


def test_load_policy_accepts_every_checkpoint_form(tiny_run):
    _, _, run = tiny_run
    stage = run / "base"
    forms = [stage, stage / "final", stage / "final" / "model.zip", stage / "checkpoints" / "step_200"]
    for form in forms:
        model, vecnorm, cfg = load_policy(form)
        assert cfg["name"] == "base" and vecnorm is not None and not vecnorm.training
        action, _ = model.predict(vecnorm.normalize_obs(np.zeros(46)), deterministic=True)
        assert action.shape == (8,) and np.all(np.abs(action) <= 1)
    assert load_policy(stage / "checkpoints" / "step_200")[0].num_timesteps == 200
    with pytest.raises(CheckpointError, match="no such file or folder"):
        load_policy(stage / "final_missing")
    with pytest.raises(CheckpointError, match="no model.zip"):
        load_policy(stage / "tensorboard")
    with pytest.raises(CheckpointError, match=r"a run folder, not a stage; name one of its stages: .*base, .*penalised"):
        load_policy(run)


def test_tanh_squashed_policy_bounds_and_consistent_log_prob():
    stage = make_stage({"n_envs": 2, "env_options": {"horizon": 50}, "ppo": {"rollout_steps": 100, "batch_size": 50}})
    venv = make_vec_env(stage)
    try:
        model, _ = build_model(stage, venv)
    finally:
        venv.close()
    assert isinstance(model.policy, TanhGaussianActorCriticPolicy) and model.policy.squash_output
    obs = th.randn(256, 46)
    with th.no_grad():
        actions, _, log_prob = model.policy(obs)
        _, log_prob_again, entropy = model.policy.evaluate_actions(obs, actions)
    assert th.all(actions.abs() < 1) and actions.abs().max() > 0.5  # squashed, not clipped
    assert entropy is None  # PPO then uses SB3's -log_prob estimate
    assert th.allclose(log_prob, log_prob_again, atol=1e-4)  # the PPO ratio starts at 1



def test_mean_bound_keeps_the_pre_tanh_mean_bounded_and_survives_save_load(tmp_path):
    stage = make_stage({"n_envs": 2, "env_options": {"horizon": 50}, "ppo": {"rollout_steps": 100, "batch_size": 50},
                        "policy": {"mean_bound": 2.0}})
    venv = make_vec_env(stage)
    try:
        model, _ = build_model(stage, venv)
    finally:
        venv.close()
    with th.no_grad():
        model.policy.action_net.bias.fill_(50.0)  # a mean far past tanh's saturation
        obs = th.randn(64, 46)
        latent = model.policy.mlp_extractor.forward_actor(obs)
        mean = model.policy.get_distribution(obs).distribution.mean
        assert th.all(mean <= 2.0) and th.all(mean > 1.9)  # b tanh(m / b), m >> b
        unbounded = model.policy.action_net(latent)
        assert th.all(unbounded > 40.0)
        actions, _, log_prob = model.policy(obs)
        _, log_prob_again, _ = model.policy.evaluate_actions(obs, actions)
    assert th.all(th.isfinite(log_prob)) and th.allclose(log_prob, log_prob_again, atol=1e-3)
    model.save(tmp_path / "m.zip")
    from stable_baselines3 import PPO

    assert PPO.load(tmp_path / "m.zip").policy.mean_bound == 2.0

def test_kill_9_then_rerun_resumes_the_latest_checkpoint_exactly(tmp_path, capture_learn, capsys):
    config = {
        **TINY,
        "run": "killed",
        "stages": [{"name": "first", "timesteps": 100}, {"name": "long", "start_from": "first", "timesteps": 6000}],
    }
    path = write_config(tmp_path, config)
    runs = tmp_path / "runs"
    cmd = [sys.executable, "-m", "rs_panda_grasp.curriculum", str(path), "--runs-dir", str(runs), "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    stage = runs / "killed" / "long"
    try:
        wait_for(lambda: (stage / "checkpoints" / "step_200" / "model.zip").is_file(), proc, "checkpoints/step_200")
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    assert not (stage / "DONE").exists() and not (stage / "final").exists()
    first_stamp = (runs / "killed" / "first" / "final" / "model.zip").stat().st_mtime_ns
    steps = sorted(int(p.name[5:]) for p in (stage / "checkpoints").glob("step_*"))
    assert steps[-1] >= 200
    latest = stage / "checkpoints" / f"step_{steps[-1]}"
    kept = {p.name: p.read_bytes() for p in latest.iterdir()}

    resumed = capture_learn(PPO)  # the rerun, in this process, so that its model can be looked at
    assert main([str(path), "--runs-dir", str(runs), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "first: PPO on PandaGraspCube, 100 steps: done, skipping" in out
    assert f"resuming from checkpoints/step_{steps[-1]} ({steps[-1]:,} of 6,000 steps)" in out
    assert "another software environment" not in out  # resumed where it began
    sessions = json.loads((stage / "environment.json").read_text())["sessions"]
    assert [s["from_step"] for s in sessions] == [0, steps[-1]]
    # the model that went on learning was the latest checkpoint exactly: policy and value weights,
    # Adam's moments, step count and VecNormalize statistics, not the warm start from first/
    assert len(resumed) == 1
    assert_resumed_from(resumed[0], latest)
    assert (stage / "DONE").is_file()
    assert (runs / "killed" / "first" / "final" / "model.zip").stat().st_mtime_ns == first_stamp
    assert {p.name: p.read_bytes() for p in latest.iterdir()} == kept  # never overwritten
    model, _, _ = load_policy(stage)
    assert model.num_timesteps == 6000
    with open(stage / "progress.csv") as fh:
        timesteps = [int(r["timesteps"]) for r in csv.DictReader(fh)]
    assert timesteps == list(range(100, 6001, 100))  # rows after the checkpoint were trimmed, none repeated
    assert not list(stage.rglob(".tmp-*"))


def test_a_second_process_on_a_stage_being_trained_is_refused_and_a_killed_holder_frees_it(tmp_path, capsys):
    """Two runs on one stage folder would race (each deletes the other's temporary files as leftovers)."""
    runs = tmp_path / "runs"
    stage = runs / "tiny" / "base"
    stage.mkdir(parents=True)
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time; from pathlib import Path; from rs_panda_grasp.files import folder_lock\n"
         "with folder_lock(Path(sys.argv[1])):\n    print('held', flush=True); time.sleep(300)", str(stage)],
        stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        assert main([str(write_config(tmp_path, TINY)), "--runs-dir", str(runs), "--no-progress"]) == 1
        err = capsys.readouterr().err.strip()
        assert err == f"{stage} is being written by another process (pid {holder.pid}); wait for it or stop it"
        assert sorted(p.name for p in stage.iterdir()) == [".lock"]  # nothing of the stage written
    finally:
        os.kill(holder.pid, signal.SIGKILL)
        holder.wait()
    assert (stage / ".lock").exists()  # left by the killed holder, but its flock died with it
    assert main([str(write_config(tmp_path, TINY)), "--runs-dir", str(runs), "--no-progress"]) == 0
    assert (stage / "DONE").is_file() and not (stage / ".lock").exists()


def interrupt_after_rows(config: Path, runs: Path, stage: Path, rows: int) -> str:
    """Run the curriculum in a subprocess, send SIGINT (Ctrl-C) once ``stage`` logged ``rows`` learning-curve
    rows, and return its output after checking it exited 130."""
    cmd = [sys.executable, "-m", "rs_panda_grasp.curriculum", str(config), "--runs-dir", str(runs), "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        wait_for(lambda: (stage / "progress.csv").is_file() and len((stage / "progress.csv").read_text().splitlines()) > rows,
                 proc, f"{rows} progress.csv rows")
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=600)
    finally:
        proc.kill()
    assert proc.returncode == 130, out
    return out


def test_ctrl_c_in_a_ppo_rollout_checkpoints_its_start_and_the_resumed_stage_ends_at_its_timesteps(tmp_path):
    """PPO throws a rollout cut short by Ctrl-C away unlearned: the checkpoint counts the steps up to its start,
    so the rerun collects it again, whole, and the stage ends at exactly its timesteps (not a part-rollout past)."""
    config = {"run": "cut", "defaults": {**TINY["defaults"], "checkpoint_every": 1_000_000, "log_every": 100},
              "stages": [{"name": "base", "timesteps": 6000}]}
    path = write_config(tmp_path, config)
    runs = tmp_path / "runs"
    stage = runs / "cut" / "base"
    interrupt_after_rows(path, runs, stage, 3)
    saved = [int(p.name[5:]) for p in (stage / "checkpoints").glob("step_*")]
    assert len(saved) == 1 and saved[0] % 100 == 0 and 0 < saved[0] < 6000, saved  # a rollout (100 steps) boundary
    assert main([str(path), "--runs-dir", str(runs), "--no-progress"]) == 0
    assert json.loads((stage / "final" / "checkpoint.json").read_text())["num_timesteps"] == 6000


def test_ctrl_c_in_dagger_with_workers_prints_no_traceback_and_the_rerun_resumes_its_rounds(tmp_path):
    """Ctrl-C reaches DAgger's worker processes too (a terminal signals the whole process group): they
    stay quiet, even while they import, the parent stops them and exits 130, and the rerun goes on after
    the latest saved round instead of round 0."""
    config = {"run": "clone", "defaults": {**TINY["defaults"], "env_options": {"horizon": 60}},
              "stages": [{"name": "base", "timesteps": 200, "policy": {"squash": "env"},
                          "pretrain": {"rounds": 8, "episodes_per_round": 16, "epochs": 1, "workers": 2}}]}
    path = write_config(tmp_path, config)
    runs = tmp_path / "runs"
    stage = runs / "clone" / "base"
    cmd = [sys.executable, "-m", "rs_panda_grasp.curriculum", str(path), "--runs-dir", str(runs), "--no-progress"]

    def ctrl_c_once(ready) -> str:
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
                                env={**os.environ, "PYTHONUNBUFFERED": "1"})
        lines = []
        try:
            for line in proc.stdout:  # the workers start right after this line: Ctrl-C lands in their imports
                lines.append(line)
                if ready(line):
                    break
            os.killpg(proc.pid, signal.SIGINT)
            out = "".join(lines) + proc.communicate(timeout=600)[0]
        finally:
            proc.kill()
        assert proc.returncode == 130, out
        assert "Traceback" not in out and "KeyboardInterrupt" not in out, out
        return out

    ctrl_c_once(lambda line: line.startswith("  pretrain: the untrained policy lifts"))
    ctrl_c_once(lambda line: line.startswith("  pretrain round 1:"))
    saved = [p.name for p in (stage / "pretrain_rounds").glob("round_*")]
    assert len(saved) == 1 and int(saved[0][6:]) >= 1 and not (stage / "checkpoints").exists(), saved
    assert main([str(path), "--runs-dir", str(runs), "--no-progress"]) == 0
    assert (stage / "DONE").is_file() and not (stage / "pretrain_rounds").exists()
    rounds = json.loads((stage / "pretrain.json").read_text())["rounds"]
    assert [r["round"] for r in rounds] == ["before", *range(8)]


def test_ctrl_c_saves_a_checkpoint_with_the_replay_buffer_and_a_rerun_resumes_it(tmp_path, capture_learn):
    """SAC, interrupted by SIGINT (Ctrl-C) between periodic checkpoints: the run saves where it is,
    replay buffer included, exits 130; the rerun loads weights, optimizers, entropy coefficient,
    statistics and the buffer itself (not an empty one)."""
    config = {
        "run": "interrupted",
        "defaults": {"algo": "sac", "env_options": {"horizon": 50}, "n_envs": 2, "checkpoint_every": 1_000_000,
                     "log_every": 100, "eval_episodes": 1,
                     "sac": {"learning_starts": 100, "batch_size": 32, "buffer_size": 5000}},
        "stages": [{"name": "base", "timesteps": 1_000_000}],
    }
    path = write_config(tmp_path, config)
    runs = tmp_path / "runs"
    stage = runs / "interrupted" / "base"
    # two learning-curve rows (steps 100, 200): learn() is running, past learning_starts, updating
    out = interrupt_after_rows(path, runs, stage, 2)
    assert "interrupted; rerun the same command to resume from the latest checkpoint" in out
    checkpoints = list((stage / "checkpoints").glob("step_*"))
    assert len(checkpoints) == 1, checkpoints  # none periodic: this one is Ctrl-C's
    saved = checkpoints[0]
    steps = int(saved.name[5:])
    assert 200 <= steps < 1_000_000 and (saved / "replay_buffer.pkl").is_file()
    assert not (stage / "final").exists() and not (stage / "DONE").exists()

    resumed = capture_learn(SAC, stop=True)
    with pytest.raises(StopAfterResume):
        main([str(path), "--runs-dir", str(runs), "--no-progress"])
    assert len(resumed) == 1
    assert_resumed_from(resumed[0], saved)
    assert resumed[0]["num_timesteps"] == steps < 5000
    # one buffer row per step of the 2 envs (Ctrl-C may land between counting a step and storing it)
    assert steps // 2 - 1 <= resumed[0]["replay_buffer"].pos <= steps // 2 and not resumed[0]["replay_buffer"].full


def test_sac_stage_keeps_replay_buffer_with_latest_checkpoint_only(tmp_path):
    config = {
        "run": "sac",
        "defaults": {"algo": "sac", "env_options": {"horizon": 50}, "n_envs": 2, "checkpoint_every": 100,
                     "log_every": 100, "eval_episodes": 1, "sac": {"learning_starts": 100, "batch_size": 64, "buffer_size": 1000}},
        "stages": [{"name": "base", "timesteps": 300}, {"name": "tuned", "start_from": "base", "timesteps": 100}],
    }
    runs = tmp_path / "runs"
    assert main([str(write_config(tmp_path, config)), "--runs-dir", str(runs), "--no-progress"]) == 0
    stage = runs / "sac" / "base"
    buffers = sorted(p.parent.name for p in (stage / "checkpoints").glob("step_*/replay_buffer.pkl"))
    assert buffers == ["step_200"] and len(list((stage / "checkpoints").glob("step_*"))) == 2
    base, _, _ = load_policy(stage)
    tuned = load_config(tmp_path / "sac.yaml").stages[1]
    venv = make_vec_env(tuned)
    try:
        tuned_start, _ = build_model(tuned, venv, resolve_checkpoint(stage))
    finally:
        venv.close()
    assert th.equal(base.log_ent_coef, tuned_start.log_ent_coef)  # the learned entropy coefficient is carried too
    for key, value in base.policy.state_dict().items():
        assert th.equal(value, tuned_start.policy.state_dict()[key]), key
    # ...and so are the actor's, the critics' and the entropy coefficient's Adam moments
    _, saved, _ = load_from_zip_file(stage / "final" / "model.zip")
    optimizers = {"actor.optimizer": tuned_start.actor.optimizer, "critic.optimizer": tuned_start.critic.optimizer,
                  "ent_coef_optimizer": tuned_start.ent_coef_optimizer}
    assert set(optimizers) == {name for name in saved if name != "policy"}
    for name, optimizer in optimizers.items():
        assert saved[name]["state"], name
        assert_same(optimizer.state_dict(), saved[name], name)
    assert json.loads((runs / "sac" / "tuned" / "eval.json").read_text())["episodes"] == 1


def test_select_best_hands_on_the_best_scored_checkpoint(tmp_path):
    config = {
        "run": "pick",
        "defaults": {**TINY["defaults"], "select": "best"},
        "stages": [{"name": "base", "timesteps": 300}, {"name": "next", "start_from": "base", "timesteps": 100}],
    }
    runs = tmp_path / "runs"
    assert main([str(write_config(tmp_path, config)), "--runs-dir", str(runs), "--no-progress"]) == 0
    stage = runs / "pick" / "base"
    selection = json.loads((stage / "selection.json").read_text())
    names = [c["checkpoint"] for c in selection["candidates"]]
    assert names[-1] == "last" and len(names) >= 3 and all(n.startswith("checkpoints/step_") for n in names[:-1])
    key = lambda c: (c["clean_success_rate"], c["success_rate"], c["mean_return"])
    best = max(key(c) for c in selection["candidates"])
    chosen = next(c for c in selection["candidates"] if c["checkpoint"] == selection["chosen"])
    assert key(chosen) == best
    # final/ is a byte-for-byte copy of the chosen candidate, and the next stage starts from it
    assert (stage / "final" / "model.zip").read_bytes() == (stage / selection["chosen"] / "model.zip").read_bytes()
    assert (stage / "last" / "model.zip").is_file()
    chosen_model, _, _ = load_policy(stage / selection["chosen"])
    next_stage = yaml.safe_load((runs / "pick" / "next" / "stage.yaml").read_text())
    assert next_stage["start_from"] == "base"
    assert json.loads((stage / "eval.json").read_text())["num_timesteps"] == chosen_model.num_timesteps


def test_selection_scores_on_its_own_task_and_episode_count(tmp_path, monkeypatch):
    """select: best with a selection section scores every candidate on that task (its env_options
    merged over the stage's) for that many episodes, and says so in selection.json."""
    from rs_panda_grasp.training import selection as selection_module

    calls = []
    real = selection_module.evaluate_model

    def recording(model, vecnorm, stage_config, episodes, seed):
        calls.append((stage_config["env"], dict(stage_config["env_options"]), episodes))
        return real(model, vecnorm, stage_config, episodes, seed)

    monkeypatch.setattr(selection_module, "evaluate_model", recording)
    scored_options = {"object_xy_range": [0.03, 0.03], "joint_noise": 0.01}
    config = {
        "run": "pick",
        "defaults": {**TINY["defaults"], "select": "best",
                     "selection": {"env": "PandaGraspSmallCube", "env_options": scored_options, "episodes": 3}},
        "stages": [{"name": "base", "timesteps": 200}],
    }
    runs = tmp_path / "runs"
    assert main([str(write_config(tmp_path, config)), "--runs-dir", str(runs), "--no-progress"]) == 0
    selection = json.loads((runs / "pick" / "base" / "selection.json").read_text())
    assert len(calls) == len(selection["candidates"]) >= 2
    for env, options, episodes in calls:
        assert (env, episodes) == ("PandaGraspSmallCube", 3)
        assert {k: options[k] for k in scored_options} == scored_options
        assert options["horizon"] == 50  # the stage's own options carry over
    assert selection["episodes"] == 3 and selection["env"] == "PandaGraspSmallCube"
    assert selection["env_options"]["object_xy_range"] == [0.03, 0.03]
    # the stage's own evaluation (eval.json) stays on the stage's task and eval_episodes
    assert json.loads((runs / "pick" / "base" / "eval.json").read_text())["episodes"] == TINY["defaults"]["eval_episodes"]


def test_reselect_chooses_final_again_without_training_and_loses_nothing(tmp_path):
    """--reselect on a stage trained with select: last: no training step, the last weights kept in
    last/, the previous records in previous_selection/, final/ the best-scored candidate under the
    config's new selection; refused for any other change of the config, and a second time."""
    trained = {"run": "again", "defaults": dict(TINY["defaults"]), "stages": [{"name": "base", "timesteps": 300}]}
    runs = tmp_path / "runs"
    assert main([str(write_config(tmp_path, trained)), "--runs-dir", str(runs), "--no-progress"]) == 0
    stage = runs / "again" / "base"
    last_weights = (stage / "final" / "model.zip").read_bytes()
    curve = (stage / "progress.csv").read_bytes()
    old_yaml = (stage / "stage.yaml").read_text()
    assert not (stage / "last").exists() and len(list((stage / "checkpoints").glob("step_*"))) >= 2

    scored = {"object_xy_range": [0.02, 0.02]}
    reselected = {**trained, "defaults": {**trained["defaults"], "select": "best", "eval_episodes": 3,
                                          "selection": {"episodes": 2, "env_options": scored}}}
    path = write_config(tmp_path, reselected)
    assert main([str(path), "--runs-dir", str(runs), "--no-progress"]) == 2  # a plain run refuses the changed config
    assert (stage / "final" / "model.zip").read_bytes() == last_weights
    assert main([str(path), "--runs-dir", str(runs), "--check", "--reselect"]) == 0  # nothing to refuse, nothing done
    assert not (stage / "previous_selection").exists()
    assert main([str(path), "--runs-dir", str(runs), "--reselect"]) == 0

    assert (stage / "last" / "model.zip").read_bytes() == last_weights
    assert (stage / "previous_selection" / "stage.yaml").read_text() == old_yaml
    assert json.loads((stage / "previous_selection" / "eval.json").read_text())["episodes"] == 2
    assert (stage / "progress.csv").read_bytes() == curve  # nothing was trained
    selection = json.loads((stage / "selection.json").read_text())
    assert selection["episodes"] == 2 and selection["env_options"]["object_xy_range"] == [0.02, 0.02]
    names = [c["checkpoint"] for c in selection["candidates"]]
    assert names[-1] == "last" and all(n.startswith("checkpoints/step_") for n in names[:-1]) and len(names) >= 3
    assert (stage / "final" / "model.zip").read_bytes() == (stage / selection["chosen"] / "model.zip").read_bytes()
    now = yaml.safe_load((stage / "stage.yaml").read_text())
    assert now["select"] == "best" and now["eval_episodes"] == 3
    assert json.loads((stage / "eval.json").read_text())["episodes"] == 3 and (stage / "DONE").is_file()
    assert main([str(path), "--runs-dir", str(runs), "--check"]) == 0  # the folder now is what the config gives

    before = {p: p.read_bytes() for p in stage.rglob("*") if p.is_file()}
    assert main([str(path), "--runs-dir", str(runs), "--reselect"]) == 0  # the same selection again: nothing to do
    more = {**reselected, "defaults": {**reselected["defaults"], "selection": {"episodes": 3, "env_options": scored}}}
    assert main([str(write_config(tmp_path, more)), "--runs-dir", str(runs), "--check", "--reselect"]) == 2  # --check says it too
    assert main([str(write_config(tmp_path, more)), "--runs-dir", str(runs), "--reselect"]) == 2  # once only: previous_selection/ exists
    longer = {**reselected, "stages": [{"name": "base", "timesteps": 400}]}
    assert main([str(write_config(tmp_path, longer)), "--runs-dir", str(runs), "--reselect"]) == 2  # not a selection key
    assert {p: p.read_bytes() for p in stage.rglob("*") if p.is_file()} == before


def test_reselect_leaves_unchanged_stages_and_names_those_trained_from_a_replaced_final(tmp_path, capsys):
    config = yaml.safe_load(yaml.safe_dump(TINY))
    config["run"] = "chain"
    config["defaults"]["select"] = "best"
    runs = tmp_path / "runs"
    assert main([str(write_config(tmp_path, config)), "--runs-dir", str(runs), "--no-progress"]) == 0
    later = runs / "chain" / "penalised"
    untouched = {p: p.read_bytes() for p in later.rglob("*") if p.is_file()}
    config["stages"][0]["selection"] = {"episodes": 3}  # the base only is chosen differently
    capsys.readouterr()
    assert main([str(write_config(tmp_path, config)), "--runs-dir", str(runs), "--reselect"]) == 0
    captured = capsys.readouterr()
    assert (runs / "chain" / "base" / "previous_selection").is_dir()
    assert "penalised: selection unchanged, skipping" in captured.out
    assert {p: p.read_bytes() for p in later.rglob("*") if p.is_file()} == untouched
    assert f"note: penalised was trained from base's previous final/; remove {later} and rerun" in captured.err


def test_reselect_refuses_a_stage_without_checkpoints_or_select_best(tmp_path, capsys):
    trained = {"run": "bare", "defaults": {**TINY["defaults"], "checkpoint_every": 10_000},
               "stages": [{"name": "base", "timesteps": 200}]}
    runs = tmp_path / "runs"
    assert main([str(write_config(tmp_path, trained)), "--runs-dir", str(runs), "--no-progress"]) == 0
    assert main([str(write_config(tmp_path, trained)), "--runs-dir", str(runs), "--reselect"]) == 2
    assert "needs select: best" in capsys.readouterr().err
    best = {**trained, "defaults": {**trained["defaults"], "select": "best"}}
    assert main([str(write_config(tmp_path, best)), "--runs-dir", str(runs), "--reselect"]) == 2
    assert "no checkpoints/step_* kept" in capsys.readouterr().err
    assert (runs / "bare" / "base" / "DONE").is_file() and not (runs / "bare" / "base" / "previous_selection").exists()


def test_selection_section_is_checked_before_anything_runs(tmp_path):
    base = {"run": "bad", "defaults": dict(TINY["defaults"]), "stages": [{"name": "base", "timesteps": 100}]}
    cases = {
        "stages[0].selection: used only with select: best": {"selection": {"episodes": 50}},
        "stages[0].selection.env: unknown env 'PandaGraspCub'": {"select": "best", "selection": {"env": "PandaGraspCub"}},
        "stages[0].selection.env_options: PandaGraspCube: unknown option(s) 'object_xy_rang'":
            {"select": "best", "selection": {"env_options": {"object_xy_rang": [0.1, 0.1]}}},
        "stages[0].selection.episodes": {"select": "best", "selection": {"episodes": 0}},
    }
    for message, stage in cases.items():
        config = {**base, "stages": [{**base["stages"][0], **stage}]}
        with pytest.raises(ConfigError, match=re.escape(message)):
            load_config(write_config(tmp_path, config))
    assert not (tmp_path / "runs").exists()


def test_selection_ranks_a_collision_below_a_clean_lift():
    from rs_panda_grasp.training.selection import selection_key

    clean = {"success_rate": 0.9, "clean_success_rate": 0.9, "mean_return": 100.0}
    colliding = {"success_rate": 1.0, "clean_success_rate": 0.8, "mean_return": 200.0}
    older = {"success_rate": 0.95, "mean_return": 300.0}  # selection.json written before collisions were counted
    assert selection_key(clean) > selection_key(colliding)
    assert selection_key(older) > selection_key(clean)
    assert selection_key({**clean, "mean_return": 101.0}) > selection_key(clean)


def test_in_training_evaluation_counts_collisions_on_the_obstacle_scene(monkeypatch):
    """evaluate_model's clean success: the scripted grasp between cylinders 5.6 cm from the cube's
    centre touches them (no clean lift); at the paper's 13 cm it does not."""
    from rs_panda_grasp.scripted import ScriptedGrasp
    from rs_panda_grasp.training import evaluation

    made = []
    real_make_task = evaluation.make_task
    monkeypatch.setattr(evaluation, "make_task", lambda *a, **k: made.append(real_make_task(*a, **k)) or made[-1])

    class ScriptAsModel:
        """Stands in for an SB3 model: the scripted grasp on the env evaluate_model made."""

        def predict(self, obs, deterministic=True):
            env = made[-1]
            if env.timestep == 0:
                self.script = ScriptedGrasp()
                self.script.reset(env)
            return self.script(obs), None

    options = {"horizon": 200, "object_xy_range": [0.0, 0.0], "obstacle_gap": 0.056}
    config = {"env": "PandaGraspObstacles", "env_options": options, "policy": {"squash": False}}
    tight = evaluation.evaluate_model(ScriptAsModel(), None, config, 1, seed=0)
    assert tight["per_episode"][0]["collision_steps"] > 0 and tight["clean_success_rate"] == 0.0
    roomy = evaluation.evaluate_model(ScriptAsModel(), None, {**config, "env_options": {**options, "obstacle_gap": 0.13}}, 1, seed=0)
    assert roomy["per_episode"][0]["collision_steps"] == 0 and roomy["clean_success_rate"] == roomy["success_rate"]


def _poison_after(monkeypatch, optimizer_steps: int) -> None:
    """Make the policy's weights NaN for real, right after its ``optimizer_steps``-th Adam step (a
    diverged update): one parameter is filled with NaN, and torch, PPO and our code see what follows."""
    real_build = train_module.build_model

    def build(stage, venv, start=None):
        model, vecnorm = real_build(stage, venv, start)
        optimizer, real_step, count = model.policy.optimizer, model.policy.optimizer.step, [0]

        def step(*args, **kwargs):
            result = real_step(*args, **kwargs)
            count[0] += 1
            if count[0] == optimizer_steps:
                with th.no_grad():
                    model.policy.action_net.bias.fill_(math.nan)
            return result

        optimizer.step = step
        return model, vecnorm

    monkeypatch.setattr(train_module, "build_model", build)


NAN_RUN = {**TINY, "run": "nan", "stages": [{"name": "base", "timesteps": 1000}]}  # 2 epochs x 2 minibatches per update


def _checkpoint_weights_finite(stage: Path) -> dict[str, bool]:
    found = {}
    for folder in sorted((stage / "checkpoints").glob("step_*")):
        _, params, _ = load_from_zip_file(folder / "model.zip")
        found[folder.name] = all(bool(th.isfinite(v).all()) for v in params["policy"].values())
    return found


def test_nan_inside_an_update_ends_with_one_line_and_keeps_the_finite_checkpoints(tmp_path, monkeypatch, capsys):
    # the 2nd update's 2nd minibatch leaves NaN weights; its 3rd minibatch hands them to torch, whose
    # Normal refuses them (a ValueError); the weights, not the message, make it a divergence
    _poison_after(monkeypatch, optimizer_steps=6)
    runs = tmp_path / "runs"
    assert main([str(write_config(tmp_path, NAN_RUN)), "--runs-dir", str(runs), "--no-progress"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert "training diverged (non-finite in the policy: action_net.bias)" in err[0] and "near step 200" in err[0]
    assert "mean_bound" in err[0] and err[0].startswith(str(runs / "nan" / "base"))
    stage = runs / "nan" / "base"
    assert not (stage / "final").exists() and not (stage / "DONE").exists()
    assert _checkpoint_weights_finite(stage) == {"step_100": True}


def test_nan_weights_after_an_update_are_caught_before_they_are_checkpointed(tmp_path, monkeypatch, capsys):
    # the 2nd update's last Adam step leaves NaN weights and no error; the next rollout starts with
    # the divergence check, before the step_200 checkpoint would have saved them
    _poison_after(monkeypatch, optimizer_steps=8)
    runs = tmp_path / "runs"
    assert main([str(write_config(tmp_path, NAN_RUN)), "--runs-dir", str(runs), "--no-progress"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "training diverged (non-finite in the policy: action_net.bias)" in err[0] and "near step 200" in err[0], err
    stage = runs / "nan" / "base"
    assert not (stage / "final").exists() and not (stage / "DONE").exists()
    assert _checkpoint_weights_finite(stage) == {"step_100": True}
    # rerunning resumes from the last finite checkpoint (and, unpoisoned now, finishes)
    monkeypatch.undo()
    assert main([str(runs.parent / "nan.yaml"), "--runs-dir", str(runs), "--no-progress"]) == 0
    assert "resuming from checkpoints/step_100" in capsys.readouterr().out
    assert load_policy(stage)[0].num_timesteps == 1000


def test_a_finite_log_std_whose_std_overflows_counts_as_diverged():
    import gymnasium as gym
    import torch as th
    from stable_baselines3 import PPO

    from rs_panda_grasp.training.divergence import non_finite_parameters

    model = PPO("MlpPolicy", gym.make("Pendulum-v1"), n_steps=64, batch_size=32)
    assert non_finite_parameters(model) == []
    with th.no_grad():
        model.policy.log_std.fill_(50.0)  # std e^50: finite, absurd, not a divergence by this test
    assert non_finite_parameters(model) == []
    with th.no_grad():
        model.policy.log_std.fill_(100.0)  # e^100 overflows float32: torch refuses the distribution
    assert non_finite_parameters(model) == ["log_std (its std overflows)"]


@pytest.mark.parametrize("weights_nan, message", [
    (False, "Expected parameter loc ... to satisfy the constraint Real(), but found invalid values"),
    (True, "some other wording of the same failure"),
])
def test_divergence_is_told_by_the_weights_not_by_the_error_text(tmp_path, monkeypatch, capsys, weights_nan, message):
    real_learn = PPO.learn

    def learn_then_fail(self, total_timesteps, callback=None, **kwargs):
        real_learn(self, 200, callback=callback, **kwargs)  # two rollouts, a checkpoint at 100
        if weights_nan:
            with th.no_grad():
                self.policy.value_net.weight[0, 0] = math.nan
        raise ValueError(message)

    monkeypatch.setattr(PPO, "learn", learn_then_fail)
    runs = tmp_path / "runs"
    path = write_config(tmp_path, NAN_RUN)
    if weights_nan:
        assert main([str(path), "--runs-dir", str(runs), "--no-progress"]) == 1
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "training diverged (non-finite in the policy: value_net.weight)" in err[0], err
    else:  # torch's words with finite weights: not a divergence, the error is not hidden
        with pytest.raises(ValueError, match="invalid values"):
            main([str(path), "--runs-dir", str(runs), "--no-progress"])
    assert not (runs / "nan" / "base" / "final").exists()
    assert any((p / "model.zip").is_file() for p in (runs / "nan" / "base" / "checkpoints").glob("step_*"))


def test_scripted_start_schedule_reaches_the_envs_during_training(tmp_path, monkeypatch):
    """A real (short) training run with scripted_start 1.0 annealed to 0: the probability every
    training env holds at each episode start follows the schedule, rollout by rollout."""
    seen: dict[int, list[tuple[float, int]]] = {}
    real_reset = GraspGymEnv.reset

    def reset(self, **kwargs):
        result = real_reset(self, **kwargs)
        seen.setdefault(id(self), []).append((self.scripted_start, self.scripted_start_taken))
        return result

    monkeypatch.setattr(GraspGymEnv, "reset", reset)
    stage = make_stage({
        "env_options": {"horizon": 50, "scripted_start": 1.0, "scripted_start_steps": [5, 5]},
        "n_envs": 2, "ppo": {"rollout_steps": 100, "batch_size": 100, "n_epochs": 1},
        "timesteps": 400, "scripted_start_final": 0.0, "checkpoint_every": 1000, "log_every": 100,
    })
    train_until_final(stage, tmp_path / "stage", None, progress=False, log=lambda _: None)
    assert len(seen) == 2  # the two training envs (no evaluation env here)
    schedule = [scripted_start_probability(1.0, 0.0, t, 400) for t in (0, 100, 200, 300)]
    assert schedule == [1.0, 0.75, 0.5, 0.25]
    for resets in seen.values():
        # one 50-step episode per env per 100-step rollout; an episode starts at the end of the
        # rollout before it (SB3 resets on done), so with the probability set for that rollout
        assert [p for p, _ in resets] == [1.0, *schedule]
        assert all(taken == 5 for p, taken in resets if p == 1.0)  # certain warm starts, 5 scripted steps
    assert json.loads((tmp_path / "stage" / "final" / "checkpoint.json").read_text())["num_timesteps"] == 400


def test_a_checkpoint_start_is_compared_as_a_path_not_as_text(tiny_run, tmp_path, monkeypatch, capsys):
    """stage.yaml keeps ``start_from`` as written; a rerun giving the same checkpoint relative to the
    working directory (a fresh clone) or absolute (older runs) is the same stage; another one is not."""
    config, runs, run = tiny_run
    adapt = yaml.safe_load(yaml.safe_dump(TINY))
    adapt["run"] = "adapt"
    adapt["stages"] = [{**adapt["stages"][0], "name": "moved", "start_from": str(run / "base")}]
    absolute = tmp_path / "adapt_absolute.yaml"
    absolute.write_text(yaml.safe_dump(adapt))
    assert main([str(absolute), "--runs-dir", str(runs), "--no-progress"]) == 0
    written = yaml.safe_load((runs / "adapt" / "moved" / "stage.yaml").read_text())
    assert written["start_from"] == str(run / "base")
    capsys.readouterr()
    monkeypatch.chdir(run.parent)
    relative = tmp_path / "adapt_relative.yaml"
    relative.write_text(yaml.safe_dump({**adapt, "stages": [{**adapt["stages"][0], "start_from": f"{run.name}/base"}]}))
    assert main([str(relative), "--runs-dir", str(runs), "--no-progress"]) == 0
    assert "moved: PPO on PandaGraspCube, 300 steps: done, skipping" in capsys.readouterr().out
    other = tmp_path / "adapt_other.yaml"
    other.write_text(yaml.safe_dump({**adapt, "stages": [{**adapt["stages"][0], "start_from": f"{run.name}/base/final"}]}))
    assert main([str(other), "--runs-dir", str(runs), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "differs from" in err and "start_from" in err


def test_check_notes_a_fine_tune_that_drops_its_starts_randomisation(tmp_path, capsys):
    """Options come from defaults and the stage, not from start_from: randomisation written in the base stage
    alone is absent from its fine-tune, and --check says so (a note: moving the cube, Table 3, is meant)."""
    config = {"run": "drop", "defaults": {"env_options": {"horizon": 50}},
              "stages": [{"name": "base", "timesteps": 100, "env_options": {"joint_noise": 0.02, "object_xy_range": [0.08, 0.08]}},
                         {"name": "tuned", "start_from": "base", "timesteps": 100, "env_options": {"joint_noise": 0.02}},
                         {"name": "wider", "start_from": "tuned", "timesteps": 100,
                          "env_options": {"joint_noise": 0.02, "object_xy_range": [0.1, 0.1]}}]}
    path = write_config(tmp_path, config)
    assert main([str(path), "--runs-dir", str(tmp_path / "runs"), "--check"]) == 0
    out = capsys.readouterr().out.splitlines()
    notes = [line for line in out if line.startswith("note:")]
    assert notes == ["note: stage 'tuned' starts episodes otherwise than 'base', which it starts from: object_xy_range None "
                     "(its start [0.08, 0.08]). Options come from defaults and the stage itself, not from start_from"]
    assert out[-1].endswith(": ok, 3 stages -> " + str(tmp_path / "runs" / "drop"))  # adding randomisation is no note


def test_a_background_job_s_ignored_sigint_still_stops_pretraining(tmp_path):
    """`cmd &` in a script starts the run with SIGINT ignored. Training's handler overrode that, pretraining did
    not, so `kill -INT` stopped one phase and not the other; the run now hears it from the start."""
    config = {"run": "bg", "defaults": {**TINY["defaults"], "env_options": {"horizon": 60}},
              "stages": [{"name": "base", "timesteps": 200, "policy": {"squash": "env"},
                          "pretrain": {"rounds": 8, "episodes_per_round": 8, "epochs": 1}}]}
    path = write_config(tmp_path, config)
    cmd = [sys.executable, "-m", "rs_panda_grasp.curriculum", str(path), "--runs-dir", str(tmp_path / "runs"), "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"},
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    lines = []
    try:
        for line in proc.stdout:
            lines.append(line)
            if line.startswith("  pretrain round 0:"):
                break
        proc.send_signal(signal.SIGINT)
        out = "".join(lines) + proc.communicate(timeout=600)[0]
    finally:
        proc.kill()
    assert proc.returncode == 130 and "interrupted; rerun the same command" in out, out
