"""The one episode loop: evaluation, in-training evaluation, video, demo and the scripted grasp all run it.

``run_episode(env, policy)`` resets the task (seeded, if asked, exactly as the gymnasium front end
seeds it), lets the policy see the episode's start, then steps ``policy(obs)`` until the episode
ends or ``max_steps``. What a caller measures or draws it does in ``on_step``, called after every
step with a :class:`Step`. The loop steps on the task's lean vector path (``step_vector``) unless
``robosuite_step`` asks for robosuite's ``step`` (observables and viewer; the scripted grasp's
reference path). robosuite itself has no episode loop to use here, and SB3's
``evaluate_policy`` needs a VecEnv and a model, not a task and a scripted policy.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from rs_panda_grasp.tasks.base import PandaGraspEnv


class Policy(Protocol):
    def reset(self, env: PandaGraspEnv) -> None: ...

    def __call__(self, obs: np.ndarray) -> np.ndarray: ...


@dataclass
class Step:
    """One step as the loop saw it (``t`` counts from 0)."""

    t: int
    obs: np.ndarray
    reward: float
    info: dict[str, Any]
    done: bool


@dataclass
class Episode:
    """What every caller wants of an episode; anything more it collects in ``on_step``."""

    steps: int = 0
    ret: float = 0.0
    success_steps: int = 0
    first_success: int | None = None  # step index t of the first successful step
    info: dict[str, Any] | None = None  # the last step's info

    @property
    def success(self) -> bool:
        return self.success_steps > 0


def reset_episode(env: PandaGraspEnv, seed: int | None = None) -> None:
    """Reset the task; with ``seed``, first reseed its generator (as ``GraspGymEnv.reset(seed=...)`` does)."""
    if seed is not None:
        env.rng = np.random.default_rng(seed)
    env.reset()


def run_episode(
    env: PandaGraspEnv,
    policy: Policy,
    seed: int | None = None,
    *,
    max_steps: int | None = None,
    on_start: Callable[[PandaGraspEnv], None] | None = None,
    on_step: Callable[[Step], None] | None = None,
    robosuite_step: bool = False,
) -> Episode:
    """Run one episode of ``policy`` on ``env``; ``on_start`` sees the reset env before the policy does."""
    reset_episode(env, seed)
    if on_start is not None:
        on_start(env)
    policy.reset(env)
    obs = env.state_vector().copy()
    episode = Episode()
    for t in range(max_steps or env.horizon):
        action = policy(obs)
        if robosuite_step:
            _, reward, done, info = env.step(action)
            obs = env.state_vector().copy()
        else:
            obs, reward, terminated, truncated, info = env.step_vector(action)
            done = terminated or truncated
        episode.steps += 1
        episode.ret += reward
        episode.success_steps += int(info["success"])
        if info["success"] and episode.first_success is None:
            episode.first_success = t
        episode.info = info
        if on_step is not None:
            on_step(Step(t, obs, reward, info, bool(done)))
        if done:
            break
    return episode
