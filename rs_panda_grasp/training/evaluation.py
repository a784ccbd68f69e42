"""Deterministic evaluation of a model in training (after a stage, and to select its best checkpoint).

It runs :func:`rs_panda_grasp.rollout.run_episode` on a plain task (the task's own start: a
training warm start is an option of the gymnasium front end, which evaluation does not use).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import run_episode
from rs_panda_grasp.training.policy import squash, tanh_in_env

#: Evaluation seeds of a stage: stage seed + this offset + episode (training envs use seeds 0-15).
STAGE_EVAL_SEED_OFFSET = 10_000
#: Seeds of checkpoint selection: stage seed + this offset + episode (not the final evaluation's).
SELECTION_SEED_OFFSET = 20_000


class ModelPolicy:
    """An SB3 model with its VecNormalize (or None), acting deterministically, as a rollout policy."""

    def __init__(self, model: Any, vecnorm: Any, tanh: bool) -> None:
        self.model, self.vecnorm, self.tanh = model, vecnorm, tanh

    def reset(self, env: Any) -> None:
        pass

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        policy_obs = self.vecnorm.normalize_obs(obs) if self.vecnorm is not None else obs
        action, _ = self.model.predict(policy_obs, deterministic=True)
        return squash(action) if self.tanh else action


def evaluate_model(model: Any, vecnorm: Any, stage_config: Mapping[str, Any], episodes: int, seed: int) -> dict[str, Any]:
    """Deterministic episodes ``seed``, ``seed + 1``, ... on a fresh task of the stage: success rate
    (any success step), the rate of successes without an obstacle collision, returns and steps
    with success, per episode and averaged."""
    env = make_task(stage_config["env"], stage_config["env_options"])
    policy = ModelPolicy(model, vecnorm, tanh_in_env(stage_config))
    results = []
    collisions = [0]

    def count_collision(step: Any) -> None:
        collisions[0] += int(step.info["collision"])

    try:
        for episode in range(episodes):
            collisions[0] = 0
            e = run_episode(env, policy, seed + episode, on_step=count_collision)
            results.append({"return": e.ret, "length": e.steps, "success": e.success, "success_steps": e.success_steps,
                            "collision_steps": collisions[0]})
    finally:
        env.close()
    n = max(len(results), 1)
    return {
        "episodes": len(results),
        "success_rate": sum(r["success"] for r in results) / n,
        # lifted without touching an obstacle (equal to success_rate in scenes without obstacles)
        "clean_success_rate": sum(r["success"] and not r["collision_steps"] for r in results) / n,
        "mean_return": sum(r["return"] for r in results) / n,
        "mean_success_steps": sum(r["success_steps"] for r in results) / n,
        "per_episode": results,
    }
