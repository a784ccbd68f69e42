"""Demonstration-initialised PPO: the actor cloned from the scripted grasp (DAgger), the critic fit to returns.

Why: on randomised starts the paper's recipe, even with the reverse curriculum, lifted from q0
in ~3% of training episodes after 2.3M steps (docs/facts.md). The scripted grasp
(:mod:`rs_panda_grasp.scripted`) succeeds on every object and position, so it is a teacher: PPO
then starts from a policy that already grasps, and its updates refine it under the task's reward.

How (Ross et al. 2011, DAgger, with DART-style noise injection):
  round 0      the script acts; every visited state is labelled with the script's action;
  rounds 1..   the current policy acts, *sampling* with the stage's exploration noise (the noise
               PPO will use), while a shadow script labels the states it visits with what it would
               do; the dataset grows and the actor is refit on all of it;
  revisits    with ``revisit_failures: N``, each round the policy acts also replays up to N starts
               (by their episode seeds) whose earlier episodes did not lift, latest first, until
               one lifts: the deterministic policy misses a few percent of starts, and their
               states are otherwise labelled only once;
  last rounds  with ``mean_rounds: N``, the last N rounds the policy acts by its mean, as it is
               evaluated: the sampling noise moves it out of the states where the deterministic
               policy stalls, so only these rounds label them (docs/measurements.md: over four
               paired training seeds the 6 cm cube on R went from 92.1% to 96.75%).
From a warm start (``start_from`` with ``pretrain.rounds`` > 0: DAgger fine-tuning) every round
is the policy's: it already grasps, so its own states are the ones to label; the observation
statistics stay those it was trained with, and the dataset holds this stage's labels only. Why:
from the base policy, PPO alone with the collision penalty left 5/100 obstacle-scene episodes
with a collision, and on the conveyor lifted 62%, where the teacher lifts 40/40 on each with no
collision (docs/measurements.md).
The teacher is the script in its stateless mode (its stage chosen from the current state, not from
the episode's history) holding the hand orientation of q0 (not the noisy start's), so labels are
one function of the state: measured, the history-driven teacher let the cloned policy fall from
84/100 lifts after round 1 to 17/100 after round 2, as its closing counter labelled "lift" in
states the policy reached without a grasp; the stateless script itself lifts 99/100 on R. The actor is fit by mean squared error of its deterministic action (tanh of the mean,
for the squashed policy) to the label, clipped inside (-1, 1) so that the mean stays finite. The
observation statistics of VecNormalize are set from the dataset. Last, the critic is regressed on
the discounted returns of the final round's episodes under the stage's reward, so that PPO's first
advantages are not those of a random value function. Every env step taken here is counted
(``pretrain.json``); the curriculum reports it beside PPO's own steps.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.vec_env import VecNormalize

from rs_panda_grasp.files import atomic_write_text
from rs_panda_grasp.gym_env import GraspGymEnv, without_warm_start
from rs_panda_grasp.scripted import nominal_hand_rotation
from rs_panda_grasp.threads import single_blas_thread
from rs_panda_grasp.training.dagger_episodes import (
    EpisodeWorkers,
    GaussianActor,
    Normalizer,
    action_mean,
    action_sampler,
    collect_episode,
    policy_action,
)
from rs_panda_grasp.training.config import Stage
from rs_panda_grasp.training.dagger_checkpoint import DaggerProgress, load_round, save_round
from rs_panda_grasp.training.sections import PretrainSection, squash_mode

#: Training episodes' seeds start here (+ 100,000 per stage seed): far from evaluation seeds
#: (stage seed + 10,000 and + 20,000 in training; 424,242 and up in the shipped results).
SEED_BASE = 1_000_000


@dataclass
class PretrainResult:
    env_steps: int
    episodes: int
    rounds: list[dict[str, Any]]
    value_loss: float | None  # PPO: the critic's regression loss; SAC: the critics' last losses (None: no updates)
    wall_seconds: float

    def as_dict(self) -> dict[str, Any]:
        return {
            "env_steps": self.env_steps,
            "episodes": self.episodes,
            "rounds": self.rounds,
            "value_loss": self.value_loss,
            "wall_seconds": self.wall_seconds,
        }


def regress(
    params: list[th.nn.Parameter],
    predict: Callable[[th.Tensor], th.Tensor],
    inputs: np.ndarray,
    targets: np.ndarray,
    epochs: int,
    cfg: PretrainSection,
    rng: np.random.Generator,
) -> float:
    """Minibatch Adam on the squared error of ``predict(inputs)``; returns the last epoch's mean loss."""
    opt = th.optim.Adam(params, lr=cfg.learning_rate)
    x, y = th.as_tensor(inputs, dtype=th.float32), th.as_tensor(targets, dtype=th.float32)
    n, batch = len(x), cfg.batch_size
    loss_value = float("nan")
    for _ in range(epochs):
        order = th.as_tensor(rng.permutation(n))
        total = 0.0
        for start in range(0, n, batch):
            idx = order[start : start + batch]
            loss = ((predict(x[idx]) - y[idx]) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += loss.item() * len(idx)
        loss_value = total / n
    return loss_value


def _fit_actor(policy: Any, obs: np.ndarray, labels: np.ndarray, cfg: PretrainSection, squash: bool, rng: np.random.Generator) -> float:
    """Fit the Gaussian mean to the labels in the mean's own space: atanh(label) for the squashed policy.

    Why not the squared error of tanh(mean): its gradient vanishes once tanh saturates, so an
    overshoot is never undone. Measured: that fit left the gripper's mean at up to 38 (labels
    +-0.97, i.e. atanh 2.1), PPO's samples there rounded to +-1, and the PPO ratio overflowed
    (approx_kl inf at the first update; the policy lost every lift within 100k steps).
    """
    params = list(policy.mlp_extractor.policy_net.parameters()) + list(policy.action_net.parameters())
    targets = np.arctanh(labels) if squash else labels
    return regress(params, lambda x: policy.get_distribution(x).distribution.mean, obs, targets, cfg.epochs, cfg, rng)


def _fit_critic(policy: Any, obs: np.ndarray, returns: np.ndarray, cfg: PretrainSection, rng: np.random.Generator) -> float:
    """Fit the value function to discounted returns (PPO's first advantages then mean something)."""
    params = list(policy.mlp_extractor.value_net.parameters()) + list(policy.value_net.parameters())
    return regress(params, lambda x: policy.predict_values(x).squeeze(-1), obs, returns, cfg.value_epochs, cfg, rng)


def set_obs_statistics(vecnorm: VecNormalize, obs: np.ndarray) -> None:
    vecnorm.obs_rms.mean = obs.mean(axis=0).astype(np.float64)
    vecnorm.obs_rms.var = obs.var(axis=0).astype(np.float64)
    vecnorm.obs_rms.count = float(len(obs))


#: Episodes of the untrained policy measured before cloning (the curve's starting point).
UNTRAINED_EPISODES = 5


def deterministic_success(act: Callable[[np.ndarray], np.ndarray], env: GraspGymEnv, episodes: int, seed: int) -> dict[str, Any]:
    """Lifts of ``act`` (raw observation -> env action) before any cloning, on seeds below DAgger's."""
    successes = steps = 0
    for i in range(episodes):
        obs, _ = env.reset(seed=SEED_BASE + 100_000 * seed - 1 - i)
        success = False
        for _ in range(env.env.horizon):
            obs, _, terminated, truncated, info = env.step(act(obs))
            success |= bool(info["success"])
            steps += 1
            if terminated or truncated:
                break
        successes += int(success)
    return {"episodes": episodes, "successes": successes, "success_rate": successes / max(episodes, 1), "env_steps": steps}


def _untrained_success(policy: Any, vecnorm: VecNormalize, env: GraspGymEnv, mode: str, episodes: int, seed: int) -> dict[str, Any]:
    """The PPO policy's deterministic success as built (its mean, squashed as the env gets it)."""

    def act(obs: np.ndarray) -> np.ndarray:
        normed = vecnorm.normalize_obs(obs[None, :].astype(np.float32))
        with th.no_grad():
            mean = policy.get_distribution(th.as_tensor(normed)).distribution.mean.numpy().reshape(-1).astype(np.float64)
        return np.tanh(mean) if mode != "none" else np.clip(mean, -1.0, 1.0)

    return deterministic_success(act, env, episodes, seed)


def update_failed_starts(failed: list[int], seeds: list[int], lifted: list[bool]) -> list[int]:
    """The starts still to revisit after a round: those that failed again or newly, latest last; lifts leave."""
    done = {s for s, ok in zip(seeds, lifted) if ok}
    newly = [s for s, ok in zip(seeds, lifted) if not ok]
    return [s for s in failed if s not in done and s not in newly] + newly


def revisit_seeds(failed: list[int], limit: int) -> list[int]:
    """Up to ``limit`` of the failed starts, the latest first."""
    return failed[::-1][:limit]


def pretrain(
    model: BaseAlgorithm,
    vecnorm: VecNormalize,
    stage: Stage,
    log: Callable[[str], None] = print,
    warm: bool = False,
    rounds_folder: Path | None = None,
) -> PretrainResult:
    """Clone the scripted grasp into ``model``'s actor (DAgger), set obs statistics, fit the critic.

    ``warm``: the model was warm-started (DAgger fine-tuning): the policy acts from round 0 and the
    observation statistics are kept. Numpy's BLAS runs on one thread meanwhile (rs_panda_grasp/threads.py):
    the teacher's labels, and so the clone, are then the same on any machine. ``rounds_folder``: each
    finished round is saved there and a later call resumes after the latest (training/dagger_checkpoint.py).
    """
    with single_blas_thread():
        return _pretrain(model, vecnorm, stage, log, warm, rounds_folder)


def _pretrain(model: BaseAlgorithm, vecnorm: VecNormalize, stage: Stage, log: Callable[[str], None], warm: bool,
              rounds_folder: Path | None) -> PretrainResult:
    cfg: PretrainSection = stage.section("pretrain")
    settings = stage.settings
    mode = squash_mode(stage.config["policy"])
    squash = mode != "none"
    gamma = float(stage.section("ppo").gamma)
    policy = model.policy
    seed = settings.seed
    rng = np.random.default_rng(seed)
    th.manual_seed(seed)
    options = without_warm_start(settings.env_options)  # the task's own starts, its observation errors
    env = GraspGymEnv(task=settings.env, **options)
    done = load_round(rounds_folder, policy, vecnorm, rng) if rounds_folder is not None else None
    t0 = time.perf_counter() - (done.wall_seconds if done else 0.0)
    pool: EpisodeWorkers | None = None
    finished = False
    try:
        if done is None:
            done = DaggerProgress()
            with th.no_grad():
                policy.log_std.fill_(cfg.log_std)
            before = _untrained_success(policy, vecnorm, env, mode, min(UNTRAINED_EPISODES, cfg.episodes_per_round), seed)
            done.env_steps += before["env_steps"]
            done.rounds.append(record_before(before, warm, log))
        else:
            log(f"  pretrain: resuming after round {done.next_round - 1} of {cfg.rounds} ({rounds_folder})")
        # the grip site's rotation at q0 depends on the arm's joints alone: any reset state gives the same
        nominal = nominal_hand_rotation(env.env)
        sample_action, mean_action = action_sampler(policy), action_mean(policy)
        if cfg.workers > 1 and done.next_round < cfg.rounds:
            pool = EpisodeWorkers(cfg.workers, settings.env, options, cfg.teacher, nominal, gamma)
        for r in range(done.next_round, cfg.rounds):
            policy_acts = not (r == 0 and not warm)
            by_mean = policy_acts and r >= cfg.rounds - cfg.mean_rounds
            seeds = [SEED_BASE + 100_000 * seed + done.fresh + i for i in range(cfg.episodes_per_round)]
            done.fresh += len(seeds)
            revisits = revisit_seeds(done.failed, cfg.revisit_failures) if policy_acts else []
            seeds += revisits
            normalize = Normalizer.of(vecnorm)
            if pool is not None:
                round_episodes = pool.collect(seeds, GaussianActor(policy, mode, by_mean) if policy_acts else None, normalize)
            else:
                act = policy_action(mean_action if by_mean else sample_action, normalize, mode) if policy_acts else None
                round_episodes = [collect_episode(env, cfg.teacher, nominal, act, s, gamma) for s in seeds]
            done.episodes += len(round_episodes)
            done.env_steps += sum(len(e.obs) for e in round_episodes)
            if policy_acts:
                done.failed = update_failed_starts(done.failed, seeds, [e.success for e in round_episodes])
            round_episodes, revisited = round_episodes[: cfg.episodes_per_round], round_episodes[cfg.episodes_per_round :]
            successes = sum(e.success for e in round_episodes)
            revisit_lifts = sum(e.success for e in revisited)
            for part in (round_episodes, revisited):
                done.observations.extend(e.obs for e in part)
                done.labels.extend(e.labels for e in part)
            data_obs = np.concatenate(done.observations)
            if not warm:
                set_obs_statistics(vecnorm, data_obs)
            normed = vecnorm.normalize_obs(data_obs)
            loss = _fit_actor(policy, normed, np.concatenate(done.labels), cfg, squash, rng)
            who = "script" if not policy_acts else ("policy (mean)" if by_mean else "policy (sampled)")
            done.rounds.append({"round": r, "actor": who, "episodes": cfg.episodes_per_round, "success_rate": successes / cfg.episodes_per_round,
                                "dataset": len(data_obs), "actor_loss": loss, "revisits": len(revisited), "revisit_lifts": revisit_lifts})
            done.last_round_obs = [e.obs for e in round_episodes]
            done.last_round_returns = [e.returns for e in round_episodes]
            done.next_round = r + 1
            done.wall_seconds = time.perf_counter() - t0
            if rounds_folder is not None:
                save_round(rounds_folder, done, policy, vecnorm, rng)
            again = f", revisits lifted {revisit_lifts}/{len(revisited)}" if revisited else ""
            log(f"  pretrain round {r}: {who} lifted {successes}/{cfg.episodes_per_round}{again}, dataset {len(data_obs):,}, actor mse {loss:.4f}")
        value_obs = vecnorm.normalize_obs(np.concatenate(done.last_round_obs))
        value_loss = _fit_critic(policy, value_obs, np.concatenate(done.last_round_returns).astype(np.float32), cfg, rng)
        log(f"  pretrain critic: mse {value_loss:.3f} on {len(value_obs):,} returns")
        finished = True
    finally:
        env.close()
        if pool is not None:
            pool.close(stop_now=not finished)
    return PretrainResult(done.env_steps, done.episodes, done.rounds, value_loss, time.perf_counter() - t0)


def record_before(before: dict[str, Any], warm: bool, log: Callable[[str], None]) -> dict[str, Any]:
    """The rounds' first record: what the policy lifted before any round (PPO's and SAC's pretraining alike)."""
    who = "warm-started policy" if warm else "untrained policy"
    log(f"  pretrain: the {who} lifts {before['successes']}/{before['episodes']}")
    return {"round": "before", "actor": f"{who} (deterministic)", "episodes": before["episodes"],
            "success_rate": before["success_rate"], "dataset": 0, "actor_loss": None}


def write_result(result: PretrainResult, path: Path) -> None:
    atomic_write_text(path, json.dumps(result.as_dict(), indent=2) + "\n")  # whole or not at all, as every stage record
