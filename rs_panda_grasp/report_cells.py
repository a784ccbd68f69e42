"""One cell of the report: a stage's final policy evaluated on one distribution, and how it is printed."""

from __future__ import annotations

import json
from typing import Any

from rs_panda_grasp.evaluate_format import format_percent
from rs_panda_grasp.policies import HELD_OUT_SEED
from rs_panda_grasp.report_runs import Stage
from rs_panda_grasp.tasks.options import START_DISTRIBUTION_KEYS

#: Evaluation seeds start here, as every evaluation command's do (none of them a training seed).
REPORT_SEED = HELD_OUT_SEED
#: Options that describe the training distribution, replaced by each cell's own distribution.
DISTRIBUTION_KEYS = START_DISTRIBUTION_KEYS

_EVALUATIONS: dict[str, dict] = {}


def forget_evaluations() -> None:
    """Checkpoints may have changed since an earlier report in this process."""
    _EVALUATIONS.clear()


def evaluate_cell(stage: Stage | None, env: str, options: dict, episodes: int, workers: int | None,
                  trace: bool = False) -> dict[str, Any] | None:
    """One cell's evaluation (the same cell asked twice in a report is evaluated once); None without a final policy."""
    from rs_panda_grasp.evaluate import evaluate

    if stage is None or stage.final is None:
        return None
    key = json.dumps([str(stage.final.resolve()), env, options, episodes, trace], sort_keys=True, default=str)
    if key not in _EVALUATIONS:
        _EVALUATIONS[key] = evaluate(str(stage.final), env, options, episodes=episodes, seed=REPORT_SEED, workers=workers, trace=trace)
    return _EVALUATIONS[key]


def fraction(result: dict | None) -> str:
    if result is None:
        return "missing"
    return f"{result['successes']}/{result['episodes']}"


def percent(result: dict | None) -> str:
    """Success with its 95% interval over *distinct* episodes (one distinct episode: no interval)."""
    if result is None:
        return "missing"
    distinct = result.get("distinct_episodes", result["episodes"])
    if distinct == 1:
        outcome = "succeeds" if result["successes"] else "fails"
        if result["episodes"] == 1:
            return f"{outcome} (1 episode)"
        return f"{outcome} (1 distinct start; {result['episodes']} identical episodes)"
    lo, hi = result["success_rate_ci95"]
    text = f"{format_percent(result['success_rate'])}% ({result['successes']}/{result['episodes']}; 95% CI {100 * lo:.0f}-{100 * hi:.0f})"
    if distinct < result["episodes"]:
        text += f", only {distinct} distinct"
    return text


def on_distribution(options: dict, distribution: dict) -> dict:
    """``options`` (horizon, reward...) with the training distribution replaced by ``distribution``."""
    out = {k: v for k, v in options.items() if k not in DISTRIBUTION_KEYS}
    out.update(distribution)
    return out
