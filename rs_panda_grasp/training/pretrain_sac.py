"""Demonstration-initialised SAC: the actor cloned by DAgger, the replay buffer filled with the
demonstrations, the critics fit to them with the actor held.

Why: SAC from a random start (``configs/sac_base_sbx.yaml``, the paper's Section 6 on the fixed
cube) took 2M steps and 5.7 h here to a policy that lifts the nominal start and 19/100 of starts
with 2% joint noise (README). PPO on the robust task starts from the teacher's clone
(training/pretrain.py); this module gives SAC the same start, with what an off-policy learner can
use besides: every demonstrated transition, in its replay buffer.

How (``pretrain`` section of a SAC stage):
  rounds     DAgger as for PPO: round 0 the script acts (from a warm start, the policy), later
             rounds SAC's own actor, sampling from its Gaussian (the last ``mean_rounds`` by its
             mean); the stateless teacher labels every visited state. After each round the
             actor's pre-tanh mean is fit to atanh(label), and its log std, which SAC's actor
             computes per state and starts near 0 (std 1: noise that buries any grasp), to
             ``pretrain.log_std``.
  buffer     every transition of every round (the action taken, the task's reward, the next
             observation) goes into SAC's replay buffer raw, as SB3 stores its own: VecNormalize
             normalises at sampling. ``sac.buffer_size`` must hold them and what SAC adds.
  critics    ``pretrain.critic_updates`` of SAC's own updates on that buffer, the actor and the
             entropy coefficient put back after each one: the critics learn the clone's soft Q
             before the actor starts to climb it (a random critic would pull the clone anywhere).
Both backends (``sac.backend`` sb3 and sbx) are served by the two small adapters below.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.logger import Logger

from rs_panda_grasp.gym_env import GraspGymEnv, without_warm_start
from rs_panda_grasp.scripted import nominal_hand_rotation
from rs_panda_grasp.threads import single_blas_thread
from rs_panda_grasp.training.config import Stage
from rs_panda_grasp.training.dagger_checkpoint import SacDaggerProgress, load_sac_round, save_sac_round
from rs_panda_grasp.training.dagger_episodes import Episode, Normalizer, collect_episode
from rs_panda_grasp.training.pretrain import (
    SEED_BASE,
    UNTRAINED_EPISODES,
    PretrainResult,
    deterministic_success,
    record_before,
    regress,
    set_obs_statistics,
)
from rs_panda_grasp.training.algorithms import is_sbx_model
from rs_panda_grasp.training.sections import PretrainSection

#: The critic losses averaged into ``pretrain.json``'s ``value_loss``: the last this many updates.
CRITIC_LOSS_WINDOW = 100


class SB3Actor:
    """stable-baselines3's SAC actor: fit, act, and hold it still while the critics learn."""

    def __init__(self, model: Any) -> None:
        self.model = model

    def fit(self, obs: np.ndarray, labels: np.ndarray, log_std: float, cfg: PretrainSection, rng: np.random.Generator) -> float:
        actor = self.model.actor
        targets = np.concatenate([np.arctanh(labels), np.full_like(labels, log_std)], axis=1)

        def mean_and_log_std(x: th.Tensor) -> th.Tensor:
            mean, log_std_out, _ = actor.get_action_dist_params(x)
            return th.cat([mean, log_std_out], dim=1)

        return regress(list(actor.parameters()), mean_and_log_std, obs, targets, cfg.epochs, cfg, rng)

    def snapshot(self) -> Any:
        """What a saved DAgger round keeps of the actor (the fit touches its weights only)."""
        return copy.deepcopy(self.model.actor.state_dict())

    def restore(self, snapshot: Any) -> None:
        self.model.actor.load_state_dict(snapshot)

    def held(self) -> Any:
        m = self.model
        ent = None if m.ent_coef_optimizer is None else (m.log_ent_coef.detach().clone(), copy.deepcopy(m.ent_coef_optimizer.state_dict()))
        return copy.deepcopy(m.actor.state_dict()), copy.deepcopy(m.actor.optimizer.state_dict()), ent

    def put_back(self, held: Any) -> None:
        m = self.model
        actor, optimizer, ent = held
        m.actor.load_state_dict(actor)
        m.actor.optimizer.load_state_dict(optimizer)
        if ent is not None:
            with th.no_grad():
                m.log_ent_coef.copy_(ent[0])
            m.ent_coef_optimizer.load_state_dict(ent[1])


class SBXActor:
    """SBX's (flax) SAC actor: the same three things in JAX; its train states are immutable, so holding is a reference."""

    def __init__(self, model: Any) -> None:
        self.model = model

    def fit(self, obs: np.ndarray, labels: np.ndarray, log_std: float, cfg: PretrainSection, rng: np.random.Generator) -> float:
        import jax
        import jax.numpy as jnp
        import optax

        state = self.model.policy.actor_state
        targets = np.concatenate([np.arctanh(labels), np.full_like(labels, log_std)], axis=1).astype(np.float32)

        def loss(params: Any, x: Any, y: Any) -> Any:
            gaussian = state.apply_fn(params, x).distribution  # before the tanh
            return jnp.mean((jnp.concatenate([gaussian.loc, jnp.log(gaussian.stddev())], axis=1) - y) ** 2)

        optimizer = optax.adam(cfg.learning_rate)

        @jax.jit
        def step(params: Any, opt_state: Any, x: Any, y: Any) -> tuple[Any, Any, Any]:
            value, grads = jax.value_and_grad(loss)(params, x, y)
            updates, opt_state = optimizer.update(grads, opt_state, params)
            return optax.apply_updates(params, updates), opt_state, value

        params, opt_state = state.params, optimizer.init(state.params)
        x_all, n, loss_value = obs.astype(np.float32), len(obs), float("nan")
        for _ in range(cfg.epochs):
            order, total = rng.permutation(n), 0.0
            for start in range(0, n, cfg.batch_size):
                idx = order[start : start + cfg.batch_size]
                params, opt_state, value = step(params, opt_state, x_all[idx], targets[idx])
                total += float(value) * len(idx)
            loss_value = total / n
        self.model.policy.actor_state = state.replace(params=params)
        return loss_value

    def snapshot(self) -> Any:
        """The actor's train state as bytes, and the policy's sampling keys (its sampled actions follow them)."""
        from flax import serialization

        policy = self.model.policy
        return {"actor_state": serialization.to_bytes(policy.actor_state), "key": np.asarray(policy.key), "noise_key": np.asarray(policy.noise_key)}

    def restore(self, snapshot: Any) -> None:
        import jax.numpy as jnp
        from flax import serialization

        policy = self.model.policy
        policy.actor_state = serialization.from_bytes(policy.actor_state, snapshot["actor_state"])
        policy.key, policy.noise_key = jnp.asarray(snapshot["key"]), jnp.asarray(snapshot["noise_key"])

    def held(self) -> Any:
        return self.model.policy.actor_state, self.model.ent_coef_state

    def put_back(self, held: Any) -> None:
        self.model.policy.actor_state, self.model.ent_coef_state = held


def actor_of(model: Any) -> SB3Actor | SBXActor:
    return SBXActor(model) if is_sbx_model(model) else SB3Actor(model)


def fill_replay_buffer(model: Any, episodes: list[Episode]) -> int:
    """Add the episodes' transitions to the model's replay buffer, ``n_envs`` at a time (its layout);
    returns how many went in (a remainder of fewer than ``n_envs`` is left out)."""
    buffer, n_envs = model.replay_buffer, model.n_envs
    obs = np.concatenate([e.obs for e in episodes])
    next_obs = np.concatenate([e.next_obs() for e in episodes])
    actions = np.concatenate([e.actions for e in episodes])
    rewards = np.concatenate([e.rewards for e in episodes])
    dones = np.concatenate([e.dones() for e in episodes])
    stored = len(obs) // n_envs * n_envs
    for start in range(0, stored, n_envs):
        rows = slice(start, start + n_envs)
        buffer.add(obs[rows], next_obs[rows], actions[rows], rewards[rows], dones[rows], [{} for _ in range(n_envs)])
    return stored


def warm_critics(model: Any, updates: int) -> float | None:
    """``updates`` SAC updates of one minibatch each, the actor and entropy coefficient restored after each;
    returns the mean critic loss over the last :data:`CRITIC_LOSS_WINDOW` (None without updates)."""
    actor = actor_of(model)
    logger = Logger(folder=None, output_formats=[])
    model.set_logger(logger)
    losses: list[float] = []
    for _ in range(updates):
        held = actor.held()
        model.train(gradient_steps=1, batch_size=model.batch_size)
        actor.put_back(held)
        losses.append(float(logger.name_to_value["train/critic_loss"]))
    window = losses[-CRITIC_LOSS_WINDOW:]
    return float(np.mean(window)) if window else None


def pretrain_sac(model: Any, vecnorm: Any, stage: Stage, log: Callable[[str], None] = print, warm: bool = False,
                 rounds_folder: Path | None = None) -> PretrainResult:
    """Clone the scripted grasp into a SAC ``model``'s actor, fill its replay buffer, fit its critics.

    ``warm``: the model was warm-started: the policy acts from round 0 and the observation statistics stay.
    ``rounds_folder``: each finished round is saved there and a later call resumes after the latest
    (training/dagger_checkpoint.py), to the same actor, buffer and critics as a run never stopped.
    """
    with single_blas_thread():  # the teacher's labels the same on any machine (rs_panda_grasp/threads.py)
        return _pretrain_sac(model, vecnorm, stage, log, warm, rounds_folder)


def _pretrain_sac(model: Any, vecnorm: Any, stage: Stage, log: Callable[[str], None], warm: bool, rounds_folder: Path | None) -> PretrainResult:
    cfg: PretrainSection = stage.section("pretrain")
    seed = stage.settings.seed
    gamma = float(stage.algo_params["gamma"])
    rng = np.random.default_rng(seed)
    th.manual_seed(seed)
    actor = actor_of(model)
    done = load_sac_round(rounds_folder, actor.restore, vecnorm, rng) if rounds_folder is not None else None
    options = without_warm_start(stage.settings.env_options)  # the task's own starts, its observation errors
    env = GraspGymEnv(task=stage.settings.env, **options)
    t0 = time.perf_counter() - (done.wall_seconds if done else 0.0)
    try:
        if done is None:
            done = SacDaggerProgress()
            normalize_before = Normalizer.of(vecnorm)

            def act_before(obs: np.ndarray) -> np.ndarray:
                return model.predict(normalize_before(obs[None, :].astype(np.float32)), deterministic=True)[0].reshape(-1)

            before = deterministic_success(act_before, env, min(UNTRAINED_EPISODES, cfg.episodes_per_round), seed)
            done.env_steps = before["env_steps"]
            done.rounds.append(record_before(before, warm, log))
        else:
            log(f"  pretrain: resuming after round {done.next_round - 1} of {cfg.rounds} ({rounds_folder})")
        nominal = nominal_hand_rotation(env.env)  # q0's hand rotation, as the PPO teacher holds it
        episodes = done.episodes
        for r in range(done.next_round, cfg.rounds):
            policy_acts = not (r == 0 and not warm)
            by_mean = policy_acts and r >= cfg.rounds - cfg.mean_rounds
            normalize = Normalizer.of(vecnorm)

            def act(obs: np.ndarray, normalize: Normalizer = normalize, by_mean: bool = by_mean) -> np.ndarray:
                action, _ = model.predict(normalize(obs[None, :].astype(np.float32)), deterministic=by_mean)
                return action.reshape(-1).astype(np.float64)

            seeds = [SEED_BASE + 100_000 * seed + len(episodes) + i for i in range(cfg.episodes_per_round)]
            round_episodes = [collect_episode(env, cfg.teacher, nominal, act if policy_acts else None, s, gamma) for s in seeds]
            episodes.extend(round_episodes)
            done.env_steps += sum(len(e.obs) for e in round_episodes)
            data_obs = np.concatenate([e.obs for e in episodes])
            if not warm:
                set_obs_statistics(vecnorm, data_obs)
            loss = actor.fit(vecnorm.normalize_obs(data_obs), np.concatenate([e.labels for e in episodes]), cfg.log_std, cfg, rng)
            who = "script" if not policy_acts else ("policy (mean)" if by_mean else "policy (sampled)")
            successes = sum(e.success for e in round_episodes)
            done.rounds.append({"round": r, "actor": who, "episodes": cfg.episodes_per_round, "success_rate": successes / cfg.episodes_per_round,
                                "dataset": len(data_obs), "actor_loss": loss})
            done.next_round, done.wall_seconds = r + 1, time.perf_counter() - t0
            if rounds_folder is not None:
                save_sac_round(rounds_folder, done, actor.snapshot(), vecnorm, rng)
            log(f"  pretrain round {r}: {who} lifted {successes}/{cfg.episodes_per_round}, dataset {len(data_obs):,}, actor mse {loss:.4f}")
    finally:
        env.close()
    stored = fill_replay_buffer(model, episodes)
    critic_loss = warm_critics(model, cfg.critic_updates)
    critics = "" if critic_loss is None else (f"; {cfg.critic_updates:,} critic updates, critic loss {critic_loss:.3f} "
                                              f"over the last {min(CRITIC_LOSS_WINDOW, cfg.critic_updates)}")
    log(f"  pretrain: {stored:,} transitions in the replay buffer{critics}")
    return PretrainResult(done.env_steps, len(episodes), done.rounds, critic_loss, time.perf_counter() - t0)
