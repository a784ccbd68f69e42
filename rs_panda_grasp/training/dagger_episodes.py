"""DAgger's episodes: the teacher labels every visited state while the script or the policy acts.

:func:`collect_episode` runs one episode in an env of this process. :class:`EpisodeWorkers` runs
whole episodes in worker processes, one env each (``pretrain.workers`` > 1). Collection is most of
a DAgger stage's time: the teacher's solve, the env step and one policy call per step, in one
Python thread. Every worker gets the round's policy and observation statistics; each episode draws
its actions from a torch generator seeded by the episode's own seed. So an episode depends on its
seed and the round's policy alone, and any worker count gives the same dataset, in seed order.
That dataset differs from the single-process path, which draws from the stage's one global
generator (as every shipped run did). ``tests/test_robust_training.py`` checks 2 and 3 workers agree.
"""

from __future__ import annotations

import io
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.distributions import DiagGaussianDistribution
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.vec_env import VecNormalize

from rs_panda_grasp.gym_env import GraspGymEnv
from rs_panda_grasp.processes import quiet_forkserver
from rs_panda_grasp.scripted import ScriptedGrasp
from rs_panda_grasp.threads import single_blas_thread

#: Labels are clipped to this magnitude: atanh(0.97) = 2.1 keeps the squashed mean finite.
LABEL_CLIP = 0.97


@dataclass
class Episode:
    """One episode's visited states, the teacher's (clipped) label in each, discounted returns, success;
    and its transitions as a replay buffer stores them (SAC's pretraining fills one with them): the
    action taken in each state, the reward, the observation after the last step and whether the task
    ended the episode (rather than the horizon)."""

    obs: np.ndarray
    labels: np.ndarray
    returns: np.ndarray
    success: bool
    actions: np.ndarray
    rewards: np.ndarray
    final_obs: np.ndarray
    terminated: bool

    def next_obs(self) -> np.ndarray:
        """The observation after each step."""
        return np.concatenate([self.obs[1:], self.final_obs[None, :]])

    def dones(self) -> np.ndarray:
        """Per step, 1.0 where the task ended the episode (its last step, if terminated), else 0.0."""
        out = np.zeros(len(self.obs), dtype=np.float32)
        out[-1] = float(self.terminated)
        return out


@dataclass(frozen=True)
class Normalizer:
    """``VecNormalize.normalize_obs`` with the statistics of one moment (the same numbers, without its deepcopy)."""

    mean: np.ndarray | None
    scale: np.ndarray | None
    clip: float

    @classmethod
    def of(cls, vecnorm: VecNormalize) -> "Normalizer":
        if not vecnorm.norm_obs:
            return cls(None, None, 0.0)
        return cls(vecnorm.obs_rms.mean.copy(), np.sqrt(vecnorm.obs_rms.var + vecnorm.epsilon), float(vecnorm.clip_obs))

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        if self.mean is None:
            return obs.copy()
        return np.clip((obs - self.mean) / self.scale, -self.clip, self.clip).astype(np.float32)


def is_plain_gaussian(policy: Any) -> bool:
    """SB3's diagonal Gaussian with its own mean (the ``squash: env`` and ``false`` policies)."""
    return (type(policy.action_dist) is DiagGaussianDistribution
            and type(policy)._get_action_dist_from_latent is ActorCriticPolicy._get_action_dist_from_latent)


def gaussian_sample(mean: th.Tensor, log_std: th.Tensor, generator: th.Generator | None = None) -> th.Tensor:
    """SB3's diagonal Gaussian sample (``Normal.rsample``: mean + eps * std, eps from ``normal_``), from ``generator``
    (None: torch's default one, as SB3 draws)."""
    std = th.ones_like(mean) * log_std.exp()
    return mean + th.empty_like(mean).normal_(generator=generator) * std


def action_sampler(policy: Any) -> Callable[[th.Tensor], th.Tensor]:
    """``obs -> policy.get_distribution(obs).sample()``, cheaper per call where the policy is SB3's diagonal Gaussian.

    Why: DAgger samples one action per env step, and building a torch ``Normal`` (its argument
    checks included) cost ~20% of the sampling. For the plain Gaussian this runs the same
    operations without the object: the actor's mean, std = ones * exp(log_std), then
    ``Normal.rsample``'s mean + eps * std with eps from ``normal_()`` (SB3's ``sample`` is
    ``rsample``), so the numbers are the same to the bit (tests/test_robust_training.py). Other
    distributions (the squashed ``atanh`` policy's) go through SB3's own path.
    """
    if not is_plain_gaussian(policy):
        return lambda obs: policy.get_distribution(obs).sample()

    def sample(obs: th.Tensor) -> th.Tensor:
        features = policy.extract_features(obs, policy.pi_features_extractor)
        return gaussian_sample(policy.action_net(policy.mlp_extractor.forward_actor(features)), policy.log_std)

    return sample


def action_mean(policy: Any) -> Callable[[th.Tensor], th.Tensor]:
    """``obs -> the distribution's mode``: what a deterministic policy plays (the mean; tanh of it when squashed)."""
    return lambda obs: policy.get_distribution(obs).mode()


def policy_action(sample: Callable[[th.Tensor], th.Tensor], normalize: Callable[[np.ndarray], np.ndarray], mode: str) -> Callable[[np.ndarray], np.ndarray]:
    """The env action of a sampled policy for one observation: squash ``env`` samples pre-tanh u, true samples tanh(u)."""

    def act(obs: np.ndarray) -> np.ndarray:
        normed = normalize(obs[None, :].astype(np.float32))
        with th.no_grad():
            u = sample(th.as_tensor(normed)).numpy().reshape(-1).astype(np.float64)
        return np.tanh(u) if mode == "env" else np.clip(u, -1.0, 1.0)

    return act


def discounted(rewards: Sequence[float], gamma: float) -> np.ndarray:
    out = np.zeros(len(rewards))
    running = 0.0
    for t in range(len(rewards) - 1, -1, -1):
        running = rewards[t] + gamma * running
        out[t] = running
    return out


def collect_episode(env: GraspGymEnv, teacher: Mapping[str, Any], hold_rotation: np.ndarray,
                    act: Callable[[np.ndarray], np.ndarray] | None, seed: int, gamma: float) -> Episode:
    """One episode from ``env.reset(seed)``: the teacher labels each state; ``act`` acts (None: the teacher)."""
    obs, _ = env.reset(seed=seed)
    script = ScriptedGrasp(hold_rotation=hold_rotation, stateless=True, **teacher)
    script.reset(env.env)
    ep_obs, ep_labels, actions, rewards, success, terminated = [], [], [], [], False, False
    for _ in range(env.env.horizon):
        expert = script()
        action = expert if act is None else act(obs)
        ep_obs.append(obs.astype(np.float32))
        ep_labels.append(np.clip(expert, -LABEL_CLIP, LABEL_CLIP).astype(np.float32))
        actions.append(np.asarray(action, dtype=np.float32))
        obs, reward, terminated, truncated, info = env.step(action)
        rewards.append(reward)
        success |= bool(info["success"])
        if terminated or truncated:
            break
    return Episode(np.stack(ep_obs), np.stack(ep_labels), discounted(rewards, gamma), success,
                   np.stack(actions), np.asarray(rewards, dtype=np.float32), obs.astype(np.float32), bool(terminated))


class GaussianActor:
    """The plain Gaussian policy's actor alone (features, policy net, mean, log std), to send to workers."""

    def __init__(self, policy: Any, mode: str, deterministic: bool = False) -> None:
        net = th.nn.Sequential(policy.pi_features_extractor, policy.mlp_extractor.policy_net, policy.action_net)
        buffer = io.BytesIO()
        th.save({"net": net, "log_std": policy.log_std.detach().clone()}, buffer)
        self.state = buffer.getvalue()
        self.mode = mode
        self.deterministic = deterministic

    def samplers(self) -> Callable[[th.Generator], Callable[[th.Tensor], th.Tensor]]:
        """Loads the actor once; returns ``generator -> sampler`` (one generator per episode)."""
        parts = th.load(io.BytesIO(self.state), weights_only=False)
        net, log_std = parts["net"], parts["log_std"]

        def with_generator(generator: th.Generator) -> Callable[[th.Tensor], th.Tensor]:
            if self.deterministic:
                return lambda obs: net(obs.float())
            return lambda obs: gaussian_sample(net(obs.float()), log_std, generator)

        return with_generator


_WORKER: dict[str, Any] = {}


def _start_worker(task: str, options: Mapping[str, Any], teacher: Mapping[str, Any], hold_rotation: np.ndarray, gamma: float) -> None:
    th.set_num_threads(1)
    single_blas_thread()  # for the whole worker: the teacher's labels as in one process (rs_panda_grasp/threads.py)
    _WORKER.update(env=GraspGymEnv(task=task, **options), teacher=dict(teacher), hold_rotation=hold_rotation, gamma=gamma)


def _collect_in_worker(seeds: list[int], actor: GaussianActor | None, normalize: Normalizer) -> list[Episode]:
    w = _WORKER
    samplers = actor.samplers() if actor is not None else None
    out = []
    for seed in seeds:
        act = None
        if samplers is not None:
            act = policy_action(samplers(th.Generator().manual_seed(seed)), normalize, actor.mode)
        with th.no_grad():
            out.append(collect_episode(w["env"], w["teacher"], w["hold_rotation"], act, seed, w["gamma"]))
    return out


class EpisodeWorkers:
    """``workers`` processes with one env each; :meth:`collect` runs episodes there and returns them in seed order.

    Started by forkserver, as SB3's SubprocVecEnv: a script that trains must guard its entry point
    with ``if __name__ == "__main__":`` (the curriculum's command line does).
    """

    def __init__(self, workers: int, task: str, options: Mapping[str, Any], teacher: Mapping[str, Any],
                 hold_rotation: np.ndarray, gamma: float) -> None:
        self.workers = workers
        self._pool = ProcessPoolExecutor(workers, mp_context=quiet_forkserver(), initializer=_start_worker,
                                         initargs=(task, dict(options), dict(teacher), hold_rotation, gamma))

    def collect(self, seeds: Sequence[int], actor: GaussianActor | None, normalize: Normalizer) -> list[Episode]:
        chunks = [list(map(int, c)) for c in np.array_split(np.asarray(seeds), self.workers) if len(c)]
        futures = [self._pool.submit(_collect_in_worker, chunk, actor, normalize) for chunk in chunks]
        return [episode for future in futures for episode in future.result()]

    def close(self, stop_now: bool = False) -> None:
        """Shut the pool down; ``stop_now`` (an interrupt, an error) ends the workers' episodes unfinished."""
        if stop_now:
            terminate = getattr(self._pool, "terminate_workers", None)  # Python >= 3.14
            if terminate is not None:
                terminate()
            else:
                for process in list((self._pool._processes or {}).values()):
                    process.terminate()
        self._pool.shutdown(cancel_futures=True)
