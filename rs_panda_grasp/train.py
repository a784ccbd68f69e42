"""Train one curriculum stage with stable-baselines3, and load what it wrote.

A stage's folder, ``runs/<run>/<stage>/``, ends up holding::

    stage.yaml                     the resolved stage config (env, env_options, algo, ...)
    progress.csv                   learning curve, one row per ``log_every`` steps
    tensorboard/                   SB3's logger in tensorboard format, plus our grasp/* scalars
    checkpoints/step_<N>/          model.zip, vecnormalize.pkl, checkpoint.json (+ replay_buffer.pkl, SAC)
    final/                         the same, at the end of the stage; with ``select: best``, a copy
                                   of the best-evaluated checkpoint (last/ then holds the last
                                   weights and selection.json every candidate's score)
    eval.json                      deterministic evaluation after the stage
    DONE                           written last

Checkpoint folders are written under a temporary name in the same folder and renamed into
place with ``os.replace``, so a checkpoint is either complete or absent; single files are written
to a temporary file beside them and renamed the same way. The order of events in
:func:`run_stage`: build envs, build or load the model, learn with the callbacks, save ``final/``,
evaluate, write ``DONE``.
"""

from __future__ import annotations

import csv
import io
import json
import os
import pickle
import shutil
import signal
import threading
import time
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
import yaml
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.distributions import SquashedDiagGaussianDistribution
from stable_baselines3.common.logger import configure
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.preprocessing import get_action_dim
from stable_baselines3.common.save_util import load_from_zip_file, recursive_setattr
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv, VecNormalize
from torch import nn
from tqdm import tqdm

from rs_panda_grasp.config import Stage, TrainingDiverged, squash_mode, stage_yaml
from rs_panda_grasp.gym_env import GraspGymEnv
from rs_panda_grasp.rewards import TERM_NAMES

ALGORITHMS: dict[str, type[BaseAlgorithm]] = {"ppo": PPO, "sac": SAC}
ACTIVATIONS: dict[str, type[nn.Module]] = {"relu": nn.ReLU, "tanh": nn.Tanh, "elu": nn.ELU, "leaky_relu": nn.LeakyReLU}
CSV_COLUMNS = (
    "timesteps",
    "wall_seconds",
    "episodes",
    "mean_return",
    "success_rate",
    "mean_success_steps",
    "mean_length",
    *(f"term_{name}" for name in TERM_NAMES),
    # Episodes that began at the task's own initial state (not a scripted_start warm start) and
    # their success rate: with a reverse curriculum, the number that predicts evaluation from q0.
    "q0_episodes",
    "q0_success_rate",
)


class CheckpointError(Exception):
    """A path that does not hold a complete checkpoint (message says what is missing)."""


# ---------------------------------------------------------------------------- atomic writes


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to a temporary file beside ``path``, then rename it over ``path``."""
    tmp = path.with_name(f".tmp-{path.name}-{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def atomic_dir(path: Path, fill: Callable[[Path], None]) -> None:
    """Let ``fill`` write a folder under a temporary name, then rename it to ``path`` (must not exist)."""
    if path.exists():
        raise FileExistsError(f"{path} exists; finished output is never overwritten")
    tmp = path.with_name(f".tmp-{path.name}-{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    fill(tmp)
    os.replace(tmp, path)


# ---------------------------------------------------------------------------- the squashed policy


class TanhGaussianActorCriticPolicy(ActorCriticPolicy):
    """SB3's actor-critic with the paper's tanh-squashed Gaussian instead of a clipped one.

    SB3 allows ``squash_output`` for PPO only with gSDE; this swaps in SB3's own
    ``SquashedDiagGaussianDistribution`` (SAC's) before the networks are built. Log-probabilities of
    stored actions are recomputed through atanh, both when sampling and when updating, so the PPO
    ratio starts at exactly 1; the entropy bonus uses SB3's -log_prob estimate (no closed form).

    ``mean_bound`` (None: unbounded, as SB3 and the paper) softly bounds the Gaussian's mean before
    the tanh, m -> b tanh(m / b), the way SB3's gSDE clips its mean. Why: an unbounded mean runs
    far past tanh's saturation, sampled actions round to +-1 in float32, their recomputed atanh is
    capped at ~8.3 far from the mean, and after one minibatch step the PPO ratio exp(new - old
    log-prob) overflows: measured, approx_kl reached 8e16 and the weights went NaN in 3 of 3
    fine-tuning runs within 29k-202k steps. With b = 3, tanh(b) = 0.995 and a sample needs ~10 std
    to saturate. The soft form keeps a gradient everywhere and leaves means within +-1 almost as they are.
    """

    def __init__(self, *args: Any, mean_bound: float | None = None, **kwargs: Any) -> None:
        self.mean_bound = mean_bound
        super().__init__(*args, **kwargs)

    def _build(self, lr_schedule: Callable[[float], float]) -> None:
        self.action_dist = SquashedDiagGaussianDistribution(get_action_dim(self.action_space))
        self._squash_output = True  # SB3 then maps actions to bounds instead of clipping them
        super()._build(lr_schedule)

    def _get_action_dist_from_latent(self, latent_pi: th.Tensor):
        mean_actions = self.action_net(latent_pi)
        if self.mean_bound is not None:
            mean_actions = self.mean_bound * th.tanh(mean_actions / self.mean_bound)
        return self.action_dist.proba_distribution(mean_actions, self.log_std)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        return {**super()._get_constructor_parameters(), "mean_bound": self.mean_bound}


class TanhActions(gym.ActionWrapper):
    """The tanh squash on the way to the env: the agent acts in pre-tanh space, the task gets tanh(u).

    Why (policy ``squash: env``): for a = tanh(u), u ~ N(m, s), log pi(a) = log N(u; m, s) - sum
    log(1 - tanh(u)^2), and the second term depends on the sample only, so PPO's ratio
    pi_new(a) / pi_old(a) equals N(u; m_new, s_new) / N(u; m_old, s_old) exactly. Storing u in the
    rollout (SB3's plain Gaussian policy, action space unbounded) and squashing here computes that
    ratio with no atanh. SB3's squashed distribution instead stores a = tanh(u) in float32 and
    recovers u by atanh: once the mean runs into saturation (the gripper's closing reward pays for
    a -> 1) samples round to exactly +-1, atanh is capped near 8.3 far from the true u, and the
    ratio overflows (measured: approx_kl inf at the first update of a run whose gripper mean was
    38; earlier fine-tuning runs went NaN). Only the entropy bonus differs: the Gaussian's.
    """

    #: SB3 needs a finite Box; tanh is 1 to float precision long before it (tanh(10) = 1 - 4e-9).
    PRE_TANH_BOUND = 100.0

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        shape = env.action_space.shape
        self.action_space = gym.spaces.Box(-self.PRE_TANH_BOUND, self.PRE_TANH_BOUND, shape=shape, dtype=np.float32)

    def action(self, action):
        return np.tanh(np.asarray(action, dtype=np.float64))


# ---------------------------------------------------------------------------- envs


class EpisodeStats(gym.Wrapper):
    """Sums reward, success and every reward term over an episode; reports them once, at its end.

    The per-step work is a handful of additions in the env's own process. The info it passes on is
    empty except at an episode's end, where it holds ``episode_stats`` (our learning curve) and
    ``episode`` (return, length, time: SB3's ep_rew_mean, as from Monitor). That is deliberate:
    SB3's DummyVecEnv deep-copies every info dict at every step, and the env's full per-step info
    (terms, contacts, an array of joint flags, ...) made that copy ~15% of training time. Nothing in
    training reads per-step info; code that wants it steps :class:`GraspGymEnv` directly.
    """

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self._t0 = time.perf_counter()
        self._clear()

    def _clear(self) -> None:
        self._return = 0.0
        self._length = 0
        self._success_steps = 0
        self._terms: dict[str, float] = dict.fromkeys(TERM_NAMES, 0.0)

    def reset(self, **kwargs: Any):
        self._clear()
        result = self.env.reset(**kwargs)
        self._from_q0 = self.env.unwrapped.env.scripted_start_taken == 0
        return result

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._return += reward
        self._length += 1
        self._success_steps += info["success"]
        terms = self._terms
        for name, value in info["terms"].items():
            terms[name] = terms.get(name, 0.0) + value
        if not (terminated or truncated):
            return obs, reward, terminated, truncated, {}
        episode_stats = {
            "return": self._return,
            "length": self._length,
            "success": self._success_steps > 0,
            "success_steps": self._success_steps,
            "from_q0": self._from_q0,
            "terms": dict(terms),
        }
        episode = {"r": self._return, "l": self._length, "t": time.perf_counter() - self._t0}
        return obs, reward, terminated, truncated, {"episode": episode, "episode_stats": episode_stats}


def make_env(task: str, options: Mapping[str, Any], tanh_actions: bool = False) -> gym.Env:
    """One task env with episode statistics (no gymnasium checker wrappers: they cost ~15% per step).

    ``tanh_actions``: the agent acts in pre-tanh space (policy ``squash: env``, :class:`TanhActions`).
    """
    env = EpisodeStats(GraspGymEnv(task=task, **options))
    return TanhActions(env) if tanh_actions else env


def tanh_in_env(stage_config: Mapping[str, Any]) -> bool:
    """Whether the stage's policy acts in pre-tanh space (PPO with ``policy.squash: env``)."""
    return stage_config.get("algo", "ppo") == "ppo" and squash_mode(stage_config.get("policy") or {}) == "env"


def make_vec_env(stage: Stage) -> VecEnv:
    """The stage's ``n_envs`` copies of its env, in one process (dummy) or one worker each (subproc)."""
    cfg = stage.config
    factories = [partial(make_env, cfg["env"], cfg["env_options"], tanh_in_env(cfg)) for _ in range(cfg["n_envs"])]
    if cfg["vec_env"] == "subproc":
        return SubprocVecEnv(factories)
    return DummyVecEnv(factories)


def configure_normalizer(vecnorm: VecNormalize, stage: Stage) -> VecNormalize:
    """Apply the stage's normalisation settings to a (new or loaded) VecNormalize."""
    norm = stage.config["normalize"]
    vecnorm.norm_obs = norm["obs"]
    vecnorm.norm_reward = norm["reward"]
    vecnorm.clip_obs = norm["clip_obs"]
    vecnorm.clip_reward = norm["clip_reward"]
    vecnorm.gamma = stage.algo_params["gamma"]
    vecnorm.training = bool(norm.get("update", True))  # false: statistics frozen during training
    return vecnorm


# ---------------------------------------------------------------------------- models


def algo_kwargs(stage: Stage) -> dict[str, Any]:
    """SB3 constructor arguments of the stage (hyperparameters, networks, seed, device)."""
    cfg, params, pol = stage.config, stage.algo_params, stage.config["policy"]
    activation = ACTIVATIONS[pol["activation"]]
    common = {"seed": cfg["seed"], "device": cfg["device"], "verbose": 0}
    if stage.algo == "ppo":
        kwargs = {k: v for k, v in params.items() if k not in ("rollout_steps", "n_steps")}
        policy_kwargs = {
            "net_arch": {"pi": list(pol["pi"]), "vf": list(pol["vf"])},
            "activation_fn": activation,
            "log_std_init": pol["log_std_init"],
            "ortho_init": pol["ortho_init"],
        }
        if squash_mode(pol) == "atanh":
            policy = TanhGaussianActorCriticPolicy
            if pol["mean_bound"] is not None:
                policy_kwargs["mean_bound"] = pol["mean_bound"]
        else:
            policy = "MlpPolicy"
        return {"policy": policy, "n_steps": stage.n_steps(), "policy_kwargs": policy_kwargs, **kwargs, **common}
    policy_kwargs = {"net_arch": {"pi": list(pol["pi"]), "qf": list(pol["qf"])}, "activation_fn": activation}
    return {"policy": "MlpPolicy", "policy_kwargs": policy_kwargs, **params, **common}


def load_weights(model: BaseAlgorithm, model_zip: Path) -> None:
    """Copy every network, optimizer state and learned variable (SAC's entropy coefficient) from a checkpoint."""
    _, params, variables = load_from_zip_file(model_zip, device=model.device)
    model.set_parameters(params, exact_match=True, device=model.device)
    for name, value in (variables or {}).items():
        recursive_setattr(model, f"{name}.data", value.data)


def build_model(stage: Stage, venv: VecEnv, start: Checkpoint | None = None) -> tuple[BaseAlgorithm, VecNormalize]:
    """A new model for the stage: from scratch, or warm-started from ``start``'s weights and statistics.

    Hyperparameters always come from this stage; only the learned state (policy and value or
    Q networks, optimizer moments, entropy coefficient, VecNormalize statistics) is carried over,
    so a fine-tuning stage can change the reward, the scene or the learning rate.
    """
    if start is None:
        norm = stage.config["normalize"]
        vecnorm = VecNormalize(venv, norm_obs=norm["obs"], norm_reward=norm["reward"], gamma=stage.algo_params["gamma"])
    else:
        vecnorm = VecNormalize.load(str(start.vecnormalize_path), venv)
    configure_normalizer(vecnorm, stage)
    with warnings.catch_warnings():
        # 1,800 steps in batches of 512 leave a truncated 4th minibatch of 264, as documented in config.py.
        warnings.filterwarnings("ignore", message="You have specified a mini-batch size")
        model = ALGORITHMS[stage.algo](env=vecnorm, **algo_kwargs(stage))
    if start is not None:
        load_weights(model, start.model_path)
    return model, vecnorm


def resume_model(stage: Stage, venv: VecEnv, ckpt: Checkpoint) -> tuple[BaseAlgorithm, VecNormalize]:
    """The stage's own latest checkpoint, as saved: weights, hyperparameters, num_timesteps, statistics."""
    vecnorm = configure_normalizer(VecNormalize.load(str(ckpt.vecnormalize_path), venv), stage)
    model = ALGORITHMS[stage.algo].load(str(ckpt.model_path), env=vecnorm, device=stage.config["device"])
    buffer = ckpt.directory / "replay_buffer.pkl"
    if stage.algo == "sac" and buffer.is_file():
        model.load_replay_buffer(str(buffer))
    return model, vecnorm


# ---------------------------------------------------------------------------- checkpoints


@dataclass(frozen=True)
class Checkpoint:
    """A complete checkpoint folder and the stage config that produced it."""

    directory: Path
    model_path: Path
    vecnormalize_path: Path | None
    stage_config: dict[str, Any]
    num_timesteps: int | None
    wall_seconds: float


def _stage_dir_of(directory: Path) -> Path:
    if directory.name in ("final", "last"):
        return directory.parent
    if directory.name.startswith("step_") and directory.parent.name == "checkpoints":
        return directory.parent.parent
    return directory


def latest_checkpoint(stage_dir: Path) -> Path | None:
    """The complete ``checkpoints/step_N`` with the largest N (temporary folders never count)."""
    steps = [p for p in (stage_dir / "checkpoints").glob("step_*") if p.name[5:].isdigit() and (p / "model.zip").is_file()]
    return max(steps, key=lambda p: int(p.name[5:]), default=None)


def resolve_checkpoint(path: str | Path) -> Checkpoint:
    """Find the checkpoint meant by a stage folder (its final/ or else its latest step), a
    ``final/`` or ``step_N/`` folder, or a ``model.zip`` path."""
    path = Path(path)
    if path.is_file():
        if path.suffix != ".zip":
            raise CheckpointError(f"{path} is not a model.zip")
        directory = path.parent
        model_path = path
    elif path.is_dir():
        directory = path
        if (path / "stage.yaml").is_file() and not (path / "model.zip").exists():
            if (path / "final" / "model.zip").is_file():
                directory = path / "final"
            else:
                directory = latest_checkpoint(path) or path
        model_path = directory / "model.zip"
        if not model_path.is_file():
            raise CheckpointError(f"{path}: no model.zip (looked for {model_path})")
    else:
        raise CheckpointError(f"{path}: no such file or folder")
    stage_file = _stage_dir_of(directory) / "stage.yaml"
    if not stage_file.is_file():
        raise CheckpointError(f"{path}: no stage.yaml (looked for {stage_file}); cannot tell the algorithm or env")
    stage_config = yaml.safe_load(stage_file.read_text())
    vecnormalize = directory / "vecnormalize.pkl"
    meta_file = directory / "checkpoint.json"
    meta = json.loads(meta_file.read_text()) if meta_file.is_file() else {}
    return Checkpoint(
        directory=directory,
        model_path=model_path,
        vecnormalize_path=vecnormalize if vecnormalize.is_file() else None,
        stage_config=stage_config,
        num_timesteps=meta.get("num_timesteps"),
        wall_seconds=float(meta.get("wall_seconds", 0.0)),
    )


def load_policy(path: str | Path, device: str = "cpu") -> tuple[BaseAlgorithm, VecNormalize | None, dict[str, Any]]:
    """Load a trained model for evaluation or video: (model, normalisation stats or None, stage config).

    ``path`` is a stage folder (its ``final/``, else its latest checkpoint), a ``final/`` or
    ``checkpoints/step_N/`` folder, or a ``model.zip``. The VecNormalize comes unpickled without
    an env, frozen (``training=False``); use ``vecnorm.normalize_obs(obs)`` on raw 46-dim states
    before ``model.predict``, or ``vecnorm.set_venv(venv)`` to wrap a VecEnv.
    """
    ckpt = resolve_checkpoint(path)
    algo = ckpt.stage_config.get("algo")
    if algo not in ALGORITHMS:
        raise CheckpointError(f"{path}: stage.yaml names unknown algo {algo!r}")
    model = ALGORITHMS[algo].load(str(ckpt.model_path), device=device)
    vecnorm = None
    if ckpt.vecnormalize_path is not None:
        with open(ckpt.vecnormalize_path, "rb") as fh:
            vecnorm = pickle.load(fh)
        vecnorm.training = False
    return model, vecnorm, ckpt.stage_config


def save_checkpoint(model: BaseAlgorithm, vecnorm: VecNormalize, directory: Path, wall_seconds: float, replay_buffer: bool) -> None:
    """Write model, statistics and metadata (and SAC's replay buffer) as one atomic folder."""

    def fill(tmp: Path) -> None:
        model.save(tmp / "model.zip")
        vecnorm.save(str(tmp / "vecnormalize.pkl"))
        if replay_buffer:
            model.save_replay_buffer(tmp / "replay_buffer.pkl")
        meta = {"num_timesteps": int(model.num_timesteps), "wall_seconds": round(wall_seconds, 3)}
        (tmp / "checkpoint.json").write_text(json.dumps(meta) + "\n")

    atomic_dir(directory, fill)


# ---------------------------------------------------------------------------- callbacks


class LearningCurve(BaseCallback):
    """Aggregates finished episodes into progress.csv rows and tensorboard scalars every ``log_every`` steps."""

    def __init__(self, csv_path: Path, log_every: int, wall_offset: float) -> None:
        super().__init__()
        self.csv_path = csv_path
        self.log_every = log_every
        self.wall_offset = wall_offset
        self.latest: dict[str, float] = {}
        self._episodes: list[dict[str, Any]] = []
        self._next_row = 0

    @property
    def wall_seconds(self) -> float:
        return self.wall_offset + time.perf_counter() - self._t0

    def _on_training_start(self) -> None:
        self._t0 = time.perf_counter()
        self._next_row = self.num_timesteps + self.log_every
        if not self.csv_path.exists():
            with open(self.csv_path, "w", newline="") as fh:
                csv.writer(fh).writerow(CSV_COLUMNS)

    def _on_step(self) -> bool:
        dones = self.locals["dones"]
        if dones.any():
            infos = self.locals["infos"]
            self._episodes.extend(infos[i]["episode_stats"] for i in np.flatnonzero(dones))
        if self.num_timesteps >= self._next_row and self._episodes:
            self._write_row()
        return True

    def _write_row(self) -> None:
        eps, n = self._episodes, len(self._episodes)
        row = {
            "timesteps": self.num_timesteps,
            "wall_seconds": round(self.wall_seconds, 2),
            "episodes": n,
            "mean_return": sum(e["return"] for e in eps) / n,
            "success_rate": sum(e["success"] for e in eps) / n,
            "mean_success_steps": sum(e["success_steps"] for e in eps) / n,
            "mean_length": sum(e["length"] for e in eps) / n,
        }
        for name in TERM_NAMES:
            row[f"term_{name}"] = sum(e["terms"].get(name, 0.0) for e in eps) / n
        from_q0 = [e for e in eps if e["from_q0"]]
        row["q0_episodes"] = len(from_q0)
        row["q0_success_rate"] = sum(e["success"] for e in from_q0) / len(from_q0) if from_q0 else float("nan")
        with open(self.csv_path, "a", newline="") as fh:
            csv.writer(fh).writerow([row[c] if isinstance(row[c], int) else f"{row[c]:.6g}" for c in CSV_COLUMNS])
        for key in CSV_COLUMNS[2:]:
            self.logger.record(f"grasp/{key}", row[key])
        self.latest = row
        self._episodes = []
        self._next_row = (self.num_timesteps // self.log_every + 1) * self.log_every


def scripted_start_probability(start: float, final: float | None, num_timesteps: int, total: int) -> float:
    """The reverse curriculum's schedule: ``start`` annealed linearly to ``final`` over the stage."""
    if final is None:
        return start
    fraction = min(max(num_timesteps / max(total, 1), 0.0), 1.0)
    return start + (final - start) * fraction


class ScriptedStartSchedule(BaseCallback):
    """Sets every env's ``scripted_start`` from the schedule at each rollout (and so on resume too)."""

    def __init__(self, start: float, final: float | None, total: int) -> None:
        super().__init__()
        self.start, self.final, self.total = start, final, total
        self.current = start

    def _on_rollout_start(self) -> None:
        self.current = scripted_start_probability(self.start, self.final, self.num_timesteps, self.total)
        self.training_env.env_method("set_scripted_start", self.current)
        self.logger.record("grasp/scripted_start", self.current)

    def _on_step(self) -> bool:
        return True


class GracefulInterrupt(BaseCallback):
    """Ctrl-C during learning stops SB3 between two env steps instead of wherever the signal lands.

    A KeyboardInterrupt raised inside a library call (tensorboard's writer holds a lock while it
    queues an event) can leave that lock held, and the process then hangs at exit: seen once on a
    loaded machine. While ``learn`` runs, the first SIGINT only sets a flag; this callback ends the
    rollout at the next step, ``train_until_final`` saves a checkpoint and raises KeyboardInterrupt
    itself. A second SIGINT interrupts at once, as usual.
    """

    def __init__(self) -> None:
        super().__init__()
        self.requested = False
        self._previous: Any = None

    def _on_training_start(self) -> None:
        if threading.current_thread() is not threading.main_thread():
            return  # signal handlers can only be installed from the main thread (e.g. not in Ray workers' threads)
        self._previous = signal.getsignal(signal.SIGINT)

        def request(signum: int, frame: Any) -> None:
            if self.requested:  # the second Ctrl-C: do not wait
                raise KeyboardInterrupt
            self.requested = True

        signal.signal(signal.SIGINT, request)

    def _on_step(self) -> bool:
        return not self.requested

    def _on_training_end(self) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
            self._previous = None


class Checkpointer(BaseCallback):
    """Saves ``checkpoints/step_<N>`` every ``every`` steps, at the start of a rollout (after the last update).

    Saving between rollouts keeps the weights and num_timesteps consistent: a resumed run repeats
    no update and skips none. SAC's replay buffer (large) is kept with the latest checkpoint only.
    """

    def __init__(self, stage_dir: Path, every: int, vecnorm: VecNormalize, curve: LearningCurve, replay_buffer: bool) -> None:
        super().__init__()
        self.folder = stage_dir / "checkpoints"
        self.every = every
        self.vecnorm = vecnorm
        self.curve = curve
        self.replay_buffer = replay_buffer
        self._next = 0

    def _on_training_start(self) -> None:
        self.folder.mkdir(parents=True, exist_ok=True)
        self._next = (self.num_timesteps // self.every + 1) * self.every

    def _on_rollout_start(self) -> None:
        if self.num_timesteps >= self._next:
            self.save()
            self._next = (self.num_timesteps // self.every + 1) * self.every

    def _on_step(self) -> bool:
        return True

    def save(self) -> None:
        target = self.folder / f"step_{self.num_timesteps}"
        if target.exists():
            return
        save_checkpoint(self.model, self.vecnorm, target, self.curve.wall_seconds, self.replay_buffer)
        if self.replay_buffer:
            for old in self.folder.glob("step_*/replay_buffer.pkl"):
                if old.parent != target:
                    old.unlink()


def non_finite_parameters(model: BaseAlgorithm) -> list[str]:
    """Names of the policy's parameters (actor, critics, log_std, ...) holding NaN or inf; [] if none."""
    return [name for name, p in model.policy.named_parameters() if not bool(th.isfinite(p).all())]


class DivergenceGuard(BaseCallback):
    """Stops learning at the start of a rollout whose weights are no longer finite.

    It runs before the :class:`Checkpointer` in the callback list, so weights that went NaN in the
    last update are never saved as a checkpoint; the check is on the parameters themselves, not on
    the error torch raises when it meets them.
    """

    def __init__(self, stage_dir: Path) -> None:
        super().__init__()
        self.stage_dir = stage_dir

    def _on_rollout_start(self) -> None:
        if non_finite_parameters(self.model):
            raise diverged(self.stage_dir, self.model)

    def _on_step(self) -> bool:
        return True


def diverged(stage_dir: Path, model: BaseAlgorithm) -> TrainingDiverged:
    """The one-line error of a stage whose weights went non-finite."""
    bad = non_finite_parameters(model)
    return TrainingDiverged(
        f"{stage_dir}: training diverged (NaN in the policy: {', '.join(bad[:3])}{', ...' if len(bad) > 3 else ''}) "
        f"near step {model.num_timesteps:,}; checkpoints before it are kept and rerunning resumes from the latest; "
        "for the tanh-squashed policy set policy.mean_bound (e.g. 3.0)"
    )


class ProgressBar(BaseCallback):
    """A tqdm bar over the stage's timesteps, with the latest success rate and mean return."""

    def __init__(self, total: int, desc: str, curve: LearningCurve) -> None:
        super().__init__()
        self.total = total
        self.desc = desc
        self.curve = curve
        self.bar: tqdm | None = None
        self._shown = 0
        self._row: dict[str, float] = {}

    def _on_training_start(self) -> None:
        self._shown = self.num_timesteps
        self.bar = tqdm(total=self.total, initial=self._shown, desc=self.desc, unit="step", unit_scale=True, dynamic_ncols=True)

    def _on_step(self) -> bool:
        if self.num_timesteps - self._shown >= 500:
            if self.curve.latest and self.curve.latest is not self._row:
                self._row = self.curve.latest
                self.bar.set_postfix(success=f"{self._row['success_rate']:.0%}", ret=f"{self._row['mean_return']:.0f}", refresh=False)
            self.bar.update(self.num_timesteps - self._shown)
            self._shown = self.num_timesteps
        return True

    def _on_training_end(self) -> None:
        if self.bar is not None:
            self.bar.update(self.num_timesteps - self._shown)
            self.bar.close()


# ---------------------------------------------------------------------------- evaluation


def evaluate(model: BaseAlgorithm, vecnorm: VecNormalize | None, stage_config: Mapping[str, Any], episodes: int, seed: int) -> dict[str, Any]:
    """Deterministic episodes on a fresh env of the stage: success rate (any success step) and returns.

    Always from the task's own start state: a training-only ``scripted_start`` is switched off.
    """
    env = make_env(stage_config["env"], {**stage_config["env_options"], "scripted_start": 0.0}, tanh_in_env(stage_config))
    results = []
    try:
        for episode in range(episodes):
            obs, _ = env.reset(seed=seed + episode)
            while True:
                policy_obs = vecnorm.normalize_obs(obs) if vecnorm is not None else obs
                action, _ = model.predict(policy_obs, deterministic=True)
                obs, _, terminated, truncated, info = env.step(action)
                if terminated or truncated:
                    stats = info["episode_stats"]
                    results.append({k: stats[k] for k in ("return", "length", "success", "success_steps")})
                    break
    finally:
        env.close()
    n = max(len(results), 1)
    return {
        "episodes": len(results),
        "success_rate": sum(r["success"] for r in results) / n,
        "mean_return": sum(r["return"] for r in results) / n,
        "mean_success_steps": sum(r["success_steps"] for r in results) / n,
        "per_episode": results,
    }


# ---------------------------------------------------------------------------- one stage


def planned_timesteps(stage: Stage) -> int:
    """Where the stage will stop: PPO learns in whole rollouts, so it rounds up to one."""
    if stage.algo != "ppo":
        return stage.config["timesteps"]
    rollout = stage.n_steps() * stage.config["n_envs"]
    return -(-stage.config["timesteps"] // rollout) * rollout


def trim_csv(csv_path: Path, max_timesteps: int) -> None:
    """Drop learning-curve rows written after the checkpoint being resumed (and any torn last line)."""
    if not csv_path.is_file():
        return
    kept = [CSV_COLUMNS]
    with open(csv_path, newline="") as fh:
        for row in list(csv.reader(fh))[1:]:
            if len(row) == len(CSV_COLUMNS) and row[0].isdigit() and int(row[0]) <= max_timesteps:
                kept.append(row)
    buf = io.StringIO()
    csv.writer(buf).writerows(kept)
    atomic_write_text(csv_path, buf.getvalue())


def run_stage(stage: Stage, stage_dir: Path, start: Path | None, progress: bool = True, log: Callable[[str], None] = print) -> dict[str, Any]:
    """Train the stage to its timesteps (resuming from its latest checkpoint if any), save, evaluate, mark DONE."""
    cfg = stage.config
    th.set_num_threads(cfg["torch_threads"])
    stage_dir.mkdir(parents=True, exist_ok=True)
    for leftover in [*stage_dir.glob(".tmp-*"), *(stage_dir / "checkpoints").glob(".tmp-*")]:
        shutil.rmtree(leftover) if leftover.is_dir() else leftover.unlink()
    if not (stage_dir / "stage.yaml").exists():
        atomic_write_text(stage_dir / "stage.yaml", stage_yaml(stage))
    final = stage_dir / "final"
    if not (final / "model.zip").is_file():
        if not (cfg["select"] == "best" and (stage_dir / "last" / "model.zip").is_file()):
            train_until_final(stage, stage_dir, start, progress, log)
        if cfg["select"] == "best":
            select_best(stage, stage_dir, log)
    model, vecnorm, _ = load_policy(final, device=cfg["device"])
    result = evaluate(model, vecnorm, cfg, cfg["eval_episodes"], seed=cfg["seed"] + 10_000)
    result["num_timesteps"] = int(model.num_timesteps)
    atomic_write_text(stage_dir / "eval.json", json.dumps(result, indent=2) + "\n")
    atomic_write_text(stage_dir / "DONE", time.strftime("%Y-%m-%dT%H:%M:%S") + "\n")
    return result


def train_until_final(stage: Stage, stage_dir: Path, start: Path | None, progress: bool, log: Callable[[str], None]) -> None:
    """The learning part of :func:`run_stage`: resume or start, learn, write ``final/``."""
    cfg = stage.config
    venv = make_vec_env(stage)
    try:
        resume = latest_checkpoint(stage_dir)
        if resume is not None:
            ckpt = resolve_checkpoint(resume)
            model, vecnorm = resume_model(stage, venv, ckpt)
            trim_csv(stage_dir / "progress.csv", model.num_timesteps)
            log(f"  resuming from {resume.relative_to(stage_dir)} ({model.num_timesteps:,} of {cfg['timesteps']:,} steps)")
            wall_offset = ckpt.wall_seconds
        else:
            (stage_dir / "progress.csv").unlink(missing_ok=True)  # rows of a run killed before its first checkpoint
            ckpt = resolve_checkpoint(start) if start is not None else None
            model, vecnorm = build_model(stage, venv, ckpt)
            wall_offset = 0.0
            if ckpt is None and cfg["pretrain"]["rounds"] > 0:
                if stage.algo != "ppo":
                    raise ValueError(f"{stage_dir}: pretrain is implemented for ppo stages only")
                from rs_panda_grasp.training.pretrain import pretrain, write_result

                result = pretrain(model, vecnorm, cfg, log)
                write_result(result, stage_dir / "pretrain.json")
                wall_offset = result.wall_seconds
                # step_0 holds the cloned policy: resuming skips pretraining and selection can pick it
                save_checkpoint(model, vecnorm, stage_dir / "checkpoints" / "step_0", wall_offset, False)
            log(f"  starting from {ckpt.directory if ckpt else ('the cloned script' if cfg['pretrain']['rounds'] else 'scratch')}")
        model.set_logger(configure(str(stage_dir / "tensorboard"), ["tensorboard"]))
        curve = LearningCurve(stage_dir / "progress.csv", cfg["log_every"], wall_offset)
        keep_buffer = stage.algo == "sac" and cfg["save_replay_buffer"]
        checkpointer = Checkpointer(stage_dir, cfg["checkpoint_every"], vecnorm, curve, keep_buffer)
        interrupt = GracefulInterrupt()
        callbacks: list[BaseCallback] = [interrupt, DivergenceGuard(stage_dir), curve, checkpointer]
        if cfg["scripted_start_final"] is not None:
            start_p = float(cfg["env_options"].get("scripted_start", 0.0))
            callbacks.append(ScriptedStartSchedule(start_p, cfg["scripted_start_final"], cfg["timesteps"]))
        if progress:
            callbacks.append(ProgressBar(planned_timesteps(stage), stage.name, curve))
        remaining = cfg["timesteps"] - model.num_timesteps
        if remaining > 0:
            try:
                model.learn(remaining, callback=CallbackList(callbacks), reset_num_timesteps=False, log_interval=1)
                if interrupt.requested:
                    raise KeyboardInterrupt  # stopped cleanly at a step: save below, then tell the CLI
            except KeyboardInterrupt:
                if not non_finite_parameters(model):
                    checkpointer.save()  # Ctrl-C: keep what was learned; rerunning resumes from here
                raise
            except ValueError as exc:
                # e.g. torch refusing a distribution built from NaN weights inside an update; what
                # makes it a divergence is the weights themselves, whatever the message says
                if not non_finite_parameters(model):
                    raise
                raise diverged(stage_dir, model) from exc  # save nothing from here
        wall = curve.wall_seconds if remaining > 0 else wall_offset
        save_checkpoint(model, vecnorm, stage_dir / ("last" if cfg["select"] == "best" else "final"), wall, keep_buffer)
    finally:
        venv.close()


def select_best(stage: Stage, stage_dir: Path, log: Callable[[str], None] = print) -> Path:
    """Score every checkpoint and the last weights by a deterministic evaluation; copy the best to ``final/``.

    PPO's deterministic policy can swing between checkpoints (measured: success from q0 at 2.0M,
    2.25M and 2.75M steps, none at 2.5M and 3.0M), so, like rl-zoo3's EvalCallback best model,
    the stage hands on its best evaluated weights rather than its last. Score: success rate, then
    mean return; on a tie the later checkpoint. Every score goes to ``selection.json``.
    """
    cfg = stage.config
    candidates = sorted(
        (p for p in (stage_dir / "checkpoints").glob("step_*") if (p / "model.zip").is_file()), key=lambda p: int(p.name[5:])
    )
    candidates.append(stage_dir / "last")
    episodes = max(cfg["eval_episodes"], 1)
    scores = []
    for path in candidates:
        model, vecnorm, _ = load_policy(path, device=cfg["device"])
        result = evaluate(model, vecnorm, cfg, episodes, seed=cfg["seed"] + 20_000)
        scores.append(
            {"checkpoint": str(path.relative_to(stage_dir)), "num_timesteps": int(model.num_timesteps),
             "success_rate": result["success_rate"], "mean_return": result["mean_return"]}
        )
        log(f"  {scores[-1]['checkpoint']}: success {result['success_rate']:.0%}, return {result['mean_return']:.1f}")
    best = max(range(len(scores)), key=lambda i: (scores[i]["success_rate"], scores[i]["mean_return"], i))
    chosen = candidates[best]
    atomic_dir(stage_dir / "final", lambda tmp: shutil.copytree(chosen, tmp, dirs_exist_ok=True))
    selection = {"episodes": episodes, "chosen": scores[best]["checkpoint"], "candidates": scores}
    atomic_write_text(stage_dir / "selection.json", json.dumps(selection, indent=2) + "\n")
    log(f"  selected {scores[best]['checkpoint']} ({scores[best]['num_timesteps']:,} steps) as final/")
    return chosen
