"""Checkpoint selection (``select: best``): score every checkpoint, hand on the best as ``final/``.

Like rl-zoo3's best model of its ``EvalCallback``, but after training, over the kept checkpoints:
an ``EvalCallback`` during learning would evaluate on the training schedule's cadence, inside the
rollout loop, with a VecEnv of its own.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

from rs_panda_grasp.files import atomic_dir, atomic_write_json
from rs_panda_grasp.training.checkpoints import load_policy, step_checkpoints
from rs_panda_grasp.training.config import Stage, selection_task
from rs_panda_grasp.training.evaluation import SELECTION_SEED_OFFSET, evaluate_model


def selection_key(score: dict) -> tuple[float, float, float]:
    """Rank of a checkpoint's score: lifts without an obstacle collision first (the obstacle
    stage's goal; measured, success and return alone picked a checkpoint with 15/200 collision
    episodes over the stage's last weights with 3/200), then lifts, then mean return. Scores
    written before collisions were counted rank by success alone."""
    return (score.get("clean_success_rate", score["success_rate"]), score["success_rate"], score["mean_return"])


def select_best(stage: Stage, stage_dir: Path, log: Callable[[str], None] = print) -> Path:
    """Score every checkpoint and the last weights by a deterministic evaluation; copy the best to ``final/``.

    PPO's deterministic policy can swing between checkpoints (measured: success from q0 at 2.0M,
    2.25M and 2.75M steps, none at 2.5M and 3.0M), so the stage hands on its best evaluated weights
    rather than its last. Score (:func:`selection_key`): successes without an obstacle collision,
    then success rate, then mean return; on a tie the later checkpoint. Every score goes to
    ``selection.json``, with the task they were scored on.

    The task and episode count are the stage's ``selection`` section's (SelectionSection: by default
    the stage's own task for ``eval_episodes`` episodes).
    """
    cfg = stage.settings
    candidates = [*step_checkpoints(stage_dir), stage_dir / "last"]
    section = stage.section("selection")
    episodes = section.episodes or max(cfg.eval_episodes, 1)
    scored_on = selection_task(stage.config)
    if section.env or section.env_options:
        log(f"  selection: {episodes} episodes a candidate on {scored_on['env']} with {section.env_options}")
    scores = []
    for path in candidates:
        model, vecnorm, _ = load_policy(path, device=cfg.device)
        result = evaluate_model(model, vecnorm, scored_on, episodes, seed=cfg.seed + SELECTION_SEED_OFFSET)
        scores.append(
            {"checkpoint": str(path.relative_to(stage_dir)), "num_timesteps": int(model.num_timesteps),
             "success_rate": result["success_rate"], "clean_success_rate": result["clean_success_rate"],
             "mean_return": result["mean_return"]}
        )
        clean = "" if result["clean_success_rate"] == result["success_rate"] else f" ({result['clean_success_rate']:.0%} without a collision)"
        log(f"  {scores[-1]['checkpoint']}: success {result['success_rate']:.0%}{clean}, return {result['mean_return']:.1f}")
    best = max(range(len(scores)), key=lambda i: (*selection_key(scores[i]), i))
    chosen = candidates[best]
    atomic_dir(stage_dir / "final", lambda tmp: shutil.copytree(chosen, tmp, dirs_exist_ok=True))
    atomic_write_json(stage_dir / "selection.json", {"episodes": episodes, "env": scored_on["env"],
                                                     "env_options": scored_on["env_options"],
                                                     "chosen": scores[best]["checkpoint"], "candidates": scores})
    log(f"  selected {scores[best]['checkpoint']} ({scores[best]['num_timesteps']:,} steps) as final/")
    return chosen
