"""The paper's Figs. 5-6: PPO against SAC on one task, from the sibling runs that trained each from scratch.

The paper's claim is that SAC needs fewer environment steps and PPO less wall-clock. The pair
(:func:`pair_ppo_sac`) is two runs under the runs root, the report's own run among them, whose
first stages trained from scratch, one with PPO and one with SAC, on the same env and the same
start distribution (object range, joint noise, object offset, object mix); whatever the runs are
named. Where no such pair exists the report says why, naming each candidate's task. Curves are the success of training episodes that began at q0
(``q0_success_rate``: a PPO run with scripted warm starts is judged on the episodes evaluation
sees), as a rolling mean over :data:`SMOOTHING_EPISODES` episodes.
"""

from __future__ import annotations

import json
import pathlib
from typing import Any

from rs_panda_grasp.gym_env import split_options
from rs_panda_grasp.report_cells import DISTRIBUTION_KEYS, evaluate_cell, on_distribution, percent
from rs_panda_grasp.report_figures import curve_columns, plot_success
from rs_panda_grasp.report_runs import Stage, load_run
from rs_panda_grasp.tasks.options import randomises

#: Episodes per point of the smoothed curves: SAC logs 4 episodes a row, PPO 16.
SMOOTHING_EPISODES = 100
#: The level whose first crossing the table reports (steps and wall-clock to get there).
SUCCESS_LEVEL = 0.5


def _distribution(stage: Stage) -> dict[str, Any]:
    """The start distribution a stage trained on: the options that make episodes differ (None where off)."""
    options = stage.config.get("env_options") or {}
    return {key: value for key in DISTRIBUTION_KEYS if randomises(value := options.get(key))}


def _task(stage: Stage) -> str:
    dist = _distribution(stage)
    return stage.env + (f" ({', '.join(f'{k} {v}' for k, v in dist.items())})" if dist else " (no randomisation)")


def _from_scratch(path: pathlib.Path) -> Stage | None:
    """The run's first stage, when it trained from scratch: no warm start and no DAgger clone (whose steps and
    seconds the curve would not count)."""
    run = load_run(path)
    stage = run.stages[0] if run.stages else None
    cloned = stage is not None and int((stage.config.get("pretrain") or {}).get("rounds", 0) or 0) > 0
    return stage if stage is not None and not stage.config.get("start_from") and not cloned else None


def pair_ppo_sac(root: pathlib.Path, run_dir: pathlib.Path) -> tuple[Stage | None, Stage | None, str]:
    """(PPO stage, SAC stage, why not) for the comparison: first stages from scratch on the same task.

    Preferred: a pair with the report's own run in it, then runs named ``<run>_...``, then the
    longest-trained PPO stage. The third element says why there is no pair (empty when there is).
    """
    paths = sorted({p.resolve() for p in (root.iterdir() if root.exists() else []) if p.is_dir()} | {run_dir.resolve()})
    firsts = [stage for stage in map(_from_scratch, paths) if stage is not None]
    own = run_dir.resolve()

    def mine(stage: Stage) -> bool:
        return stage.path.parent.resolve() == own

    def named_after_mine(stage: Stage) -> bool:
        return stage.path.parent.name.startswith(run_dir.name + "_")

    sacs = sorted((s for s in firsts if s.algo == "sac"), key=lambda s: (not mine(s), not named_after_mine(s), s.path.parent.name))
    ppos = [s for s in firsts if s.algo == "ppo"]
    if not sacs:
        return None, None, f"no run under {root} whose first stage is SAC from scratch"
    pairs = [(p, sac) for sac in sacs for p in ppos if p.env == sac.env and _distribution(p) == _distribution(sac)]
    if pairs:
        ppo, sac = min(pairs, key=lambda pair: (not any(map(mine, pair)), not any(map(named_after_mine, pair)),
                                                -float(pair[0].config.get("timesteps", 0)), pair[0].path.parent.name, pair[1].path.parent.name))
        return ppo, sac, ""
    candidates = "; ".join(f"{p.path.parent.name}: {_task(p)}" for p in ppos[:4]) or "none"
    return None, sacs[0], (f"no PPO run from scratch on the task of {sacs[0].path.parent.name}, {_task(sacs[0])}, under {root} "
                           f"(PPO runs from scratch: {candidates}{'; ...' if len(ppos) > 4 else ''})")


def q0_success_curve(rows: list[dict[str, float]], window: int = SMOOTHING_EPISODES) -> list[dict[str, float]]:
    """(timesteps, wall_seconds, success) per row: the success of the last ``window`` q0 episodes."""
    cs, cw, _, cu = curve_columns(rows)
    use_q0 = bool(rows) and "q0_success_rate" in rows[0] and "q0_episodes" in rows[0]
    out, recent = [], []
    for row in rows:
        episodes = row.get("q0_episodes", 0.0) if use_q0 else row.get("episodes", 1.0)
        rate = row.get("q0_success_rate" if use_q0 else (cu or ""), float("nan"))
        if episodes > 0 and rate == rate:
            recent.append((episodes, rate))
        while len(recent) > 1 and sum(e for e, _ in recent[1:]) >= window:
            recent.pop(0)
        if recent and cs and cw:
            total = sum(e for e, _ in recent)
            out.append({"timesteps": row[cs], "wall_seconds": row[cw], "success": sum(e * r for e, r in recent) / total})
    return out


def first_reaching(curve: list[dict[str, float]], level: float = SUCCESS_LEVEL) -> dict[str, float] | None:
    """The first point of a smoothed curve at or above ``level``."""
    return next((p for p in curve if p["success"] >= level), None)


def final_steps(stage: Stage) -> str:
    """The training step of the weights the stage hands on (with ``select: best``, the chosen checkpoint's)."""
    record = stage.final / "checkpoint.json" if stage.final else None
    if record is None or not record.is_file():
        return "-"
    return f"{json.loads(record.read_text())['num_timesteps']:,}"


def training_starts(stage: Stage) -> str:
    """Where the stage's training episodes began: all at q0, or a share from scripted warm starts."""
    first = float((stage.config.get("env_options") or {}).get("scripted_start", 0.0) or 0.0)
    final = stage.config.get("scripted_start_final")
    if first <= 0.0:
        return "q0"
    share = f"{first:.0%}" if final is None or float(final) == first else f"{first:.0%} -> {float(final):.0%}"
    return f"{share} scripted warm starts"


def ppo_against_sac(root: pathlib.Path, run_dir: pathlib.Path, fig_dir: pathlib.Path, episodes: int, workers: int | None,
                    lines: list[str], missing: list[str]) -> None:
    """The report's section: both curves against steps and wall-clock, and both final policies evaluated alike."""
    lines += ["## PPO against SAC on the same task (Figs. 5-6)", ""]
    ppo, sac, why_not = pair_ppo_sac(root, run_dir)
    if ppo is None or sac is None:
        missing.append(f"PPO/SAC comparison: {why_not}")
        lines += [f"missing: {why_not}", ""]
        return
    pairs = {f"{s.path.parent.name}/{s.name} ({s.algo}{'' if s.final else ', unfinished'})": s for s in (ppo, sac)}
    curves = {label: q0_success_curve(stage.curve()) for label, stage in pairs.items()}
    plot_success(curves, fig_dir / "ppo_vs_sac.png", f"training episodes from q0 that lift, rolling mean of {SMOOTHING_EPISODES}")
    lines += [f"Both on `{_task(sac)}` from scratch. Curves: the share of training episodes from q0 that lift, over the last "
              f"{SMOOTHING_EPISODES}. Evaluation: the nominal start (one distinct episode) and {episodes} episodes with 2% joint noise, "
              "deterministic policy.", "", "![PPO against SAC](report/ppo_vs_sac.png)", "",
              f"| run | training starts | steps | training wall-clock | steps/s | first at {SUCCESS_LEVEL:.0%} (steps, wall-clock) | "
              "final/ (steps) | nominal start | 2% joint noise |", "|---|---|---|---|---|---|---|---|---|"]
    for label, stage in pairs.items():
        curve = curves[label]
        options, _ = split_options(stage.config.get("env_options") or {})  # evaluation never warm-starts
        nominal = evaluate_cell(stage, stage.env, on_distribution(options, {}), 1, workers)
        noisy = evaluate_cell(stage, stage.env, on_distribution(options, {"joint_noise": 0.02}), episodes, workers)
        end = stage.trained() or ((curve[-1]["timesteps"], curve[-1]["wall_seconds"]) if curve else None)
        first = first_reaching(curve)
        reached = f"{first['timesteps']:,.0f}, {first['wall_seconds']:,.0f} s" if first else "never"
        trained = f"{end[0]:,.0f} | {end[1]:,.0f} s | {end[0] / max(end[1], 1e-9):,.0f}" if end else "- | - | -"
        lines.append(f"| `{label}` | {training_starts(stage)} | {trained} | {reached} | {final_steps(stage)} | {percent(nominal)} | {percent(noisy)} |")
    lines += ["", "Paper: SAC reaches the task in fewer steps, PPO in less wall-clock. Wall-clock is as logged while training, "
              "on whatever else shared the machine then (runs/README.md).", ""]
