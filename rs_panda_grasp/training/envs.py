"""Training envs: one task env with episode statistics, the stage's VecEnv, its VecNormalize settings."""

from __future__ import annotations

import time
from collections.abc import Mapping
from functools import partial
from typing import Any

import gymnasium as gym
from stable_baselines3.common.vec_env import (
    DummyVecEnv,
    SubprocVecEnv,
    VecEnv,
    VecNormalize,
)

from rs_panda_grasp.gym_env import GraspGymEnv
from rs_panda_grasp.processes import quiet_forkserver
from rs_panda_grasp.rewards import TERM_NAMES
from rs_panda_grasp.training.config import Stage
from rs_panda_grasp.training.policy import TanhActions, tanh_in_env


class EpisodeStats(gym.Wrapper):
    """Sums reward, success and every reward term over an episode; reports them once, at its end.

    The per-step work is a handful of additions in the env's own process. The info it passes on is
    empty except at an episode's end, where it holds ``episode_stats`` (our learning curve) and
    ``episode`` (return, length, time: SB3's ep_rew_mean, as from Monitor). That is deliberate:
    SB3's DummyVecEnv deep-copies every info dict at every step, and the env's full per-step info
    (terms, contacts, an array of joint flags, ...) made that copy ~15% of training time, which is
    also why SB3's own ``Monitor`` (it passes every info on) is not used. Nothing in training reads
    per-step info; code that wants it steps :class:`GraspGymEnv` directly.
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
        self._from_q0 = self.env.unwrapped.scripted_start_taken == 0
        return result

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._return += reward
        self._length += 1
        self._success_steps += info["success"]
        terms = self._terms  # holds every term name (TERM_NAMES), as every step's info does
        for name, value in info["terms"].items():
            terms[name] += value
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


def make_vec_env(stage: Stage) -> VecEnv:
    """The stage's ``n_envs`` copies of its env, in one process (dummy) or one worker each (subproc)."""
    s = stage.settings
    factories = [partial(make_env, s.env, s.env_options, tanh_in_env(stage.config)) for _ in range(s.n_envs)]
    if s.vec_env == "subproc":
        quiet_forkserver()  # SB3's workers come from the same server: they leave Ctrl-C to the learner
        return SubprocVecEnv(factories, start_method="forkserver")
    return DummyVecEnv(factories)


def configure_normalizer(vecnorm: VecNormalize, stage: Stage) -> VecNormalize:
    """Apply the stage's normalisation settings to a (new or loaded) VecNormalize."""
    norm = stage.section("normalize")
    vecnorm.norm_obs = norm.obs
    vecnorm.norm_reward = norm.reward
    vecnorm.clip_obs = norm.clip_obs
    vecnorm.clip_reward = norm.clip_reward
    vecnorm.gamma = stage.algo_params["gamma"]
    vecnorm.training = bool(norm.update)  # false: statistics frozen during training
    return vecnorm
