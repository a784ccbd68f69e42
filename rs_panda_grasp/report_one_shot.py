"""Section 5.3: policies trained with every penalty from the start, beside the curriculum's last stage.

The paper trains its one-shot policy on the fixed obstacle scene (it fails to lift after 11.5M
steps). A one-shot run here is any sibling run whose name contains ``one_shot``; every one found is
scored on the paper's scene *and* on any object on R with the two cylinders, so that a run trained on
the fixed scene shows what it does off it, and one trained on the randomised scene is compared on
the distribution the curriculum's obstacle stage trained for.
"""

from __future__ import annotations

import pathlib
from dataclasses import dataclass
from typing import Any

from rs_panda_grasp.report_cells import evaluate_cell, percent
from rs_panda_grasp.report_figures import chained_curves, plot_curves
from rs_panda_grasp.report_runs import Run, Stage, load_run

#: The sibling runs this section reads are those whose name contains this.
ONE_SHOT_KEY = "one_shot"


@dataclass
class Scene:
    """One distribution the one-shot runs are scored on, with the curriculum's result there (None if unmeasured)."""

    title: str
    env: str
    options: dict[str, Any]
    curriculum: dict | None


def one_shot_runs(root: pathlib.Path, exclude: pathlib.Path) -> list[Run]:
    """Every one-shot sibling with stages: those named ``<this run>_...`` if there are any, else all of them."""
    paths = sorted(p for p in (root.iterdir() if root.exists() else [])
                   if p.is_dir() and ONE_SHOT_KEY in p.name and p.resolve() != exclude.resolve())
    own = [p for p in paths if p.name.startswith(exclude.name + "_")]
    runs = [load_run(p) for p in (own or paths)]
    return [run for run in runs if run.stages]


def training_budget(stages: list[Stage]) -> str:
    """What the stages cost together: their PPO steps and the DAgger episodes before them (the budget compared)."""
    ppo = sum(int(float(s.config.get("timesteps", 0))) for s in stages)
    dagger = sum(int((s.config.get("pretrain") or {}).get("rounds", 0)) * int((s.config.get("pretrain") or {}).get("episodes_per_round", 0))
                 for s in stages)
    where = f"{len(stages)} stages, " if len(stages) > 1 else ""
    return f"{where}{ppo:,} PPO steps after {dagger:,} DAgger episodes"


def trained_on(stage: Stage, chain: list[Stage] | None = None) -> str:
    """The stage's training distribution in a few words (scene, object positions, joint noise, object mix), then
    the budget of ``chain`` (default: the stage alone)."""
    options = stage.config.get("env_options") or {}
    xy = options.get("object_xy_range") or [0.0, 0.0]
    parts = [f"`{stage.env}`"]
    parts.append(f"xy +-{100 * float(xy[0]):.0f} x +-{100 * float(xy[1]):.0f} cm" if any(xy) else "fixed object spot")
    parts.append(f"{100 * float(options.get('joint_noise') or 0):.0f}% joint noise")
    if options.get("objects"):
        parts.append("objects " + ", ".join(str(o) for o in options["objects"]))
    if "obstacle_probability" in options:
        parts.append(f"cylinders in {100 * float(options['obstacle_probability']):.0f}% of episodes")
    return ", ".join(parts) + "; " + training_budget(chain or [stage])


def _row(label: str, stage: Stage | None, result: dict | None, chain: list[Stage] | None = None) -> str:
    where = trained_on(stage, chain) if stage is not None else "-"
    if result is None:
        return f"| {label} | {where} | missing | missing | missing | missing | missing |"
    return (f"| {label} | {where} | {percent(result)} | {result['episodes_with_collision']}/{result['episodes']} | "
            f"{result['joint_limit_step_percent']:.1f}% | {result['mean_abs_qacc']:.3f} | {result['torque_smoothness']:.4f} |")


def one_shot_section(root: pathlib.Path, run: Run, final_stage: Stage | None, scenes: list[Scene], fig_dir: pathlib.Path,
                     episodes: int, workers: int | None, seeds: str, lines: list[str], missing: list[str]) -> None:
    """Append the section: the learning curves, then one table per scene with every one-shot run and the curriculum."""
    lines += ["## One-shot training with all penalties (Section 5.3)", ""]
    runs = one_shot_runs(root, run.path)
    if not runs:
        missing.append(f"one-shot run (*{ONE_SHOT_KEY}*) under {root}")
        lines += ["missing", ""]
        return
    curves = {f"{one.name} (one-shot)": one.stages[-1].curve() for one in runs}
    if plot_curves({**curves, **chained_curves(run)}, fig_dir / "one_shot.png", "steps"):
        lines += ["![one-shot vs curriculum](report/one_shot.png)", ""]
    lines += ["A one-shot run trains every penalty from the start with about the curriculum's total budget; each is "
              "scored where it trained and where it did not. The curriculum's row names its final stage's distribution "
              "and the whole chain's budget.", ""]
    for scene in scenes:
        lines += [f"{scene.title}, {episodes} episodes, {seeds}.", "",
                  "| policy | trained on | success | episodes with collision | steps with a joint in the 15% band "
                  "| mean abs(qddot) | torque smoothness |",
                  "|---|---|---|---|---|---|---|",
                  _row("curriculum's final stage", final_stage, scene.curriculum, run.stages)]
        for one in runs:
            stage = one.stages[-1]
            lines.append(_row(f"one-shot (`{one.name}`)", stage, evaluate_cell(stage, scene.env, scene.options, episodes, workers)))
        lines.append("")
    lines += ["Paper: one-shot fails to lift after 11.5M steps.", ""]
