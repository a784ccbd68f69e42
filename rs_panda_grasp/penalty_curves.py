"""Learning curves behind the penalty weights: each term's value and the success rate against steps.

The runs are ``configs/recommended_weights.yaml`` (each penalty alone from the recommended base at
weights around the recommended one, 150k steps) beside the recommended curriculum's own
fine-tuning stages. progress.csv logs every reward term *unweighted* (per episode, summed over its
steps), so the term per step is the objective itself, comparable across weights:
``term_joint_limits`` per step is minus the number of joints in the 15% band, ``term_smoothness``
is ``-tanh(mean |qddot|)``, ``term_collision`` minus the collision steps' share.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

#: The objectives and where their curves come from: (term, title, [(stage dir, label), ...]).
#: Paths are relative to the runs folder. A label of None is the recommended curriculum's own stage,
#: labelled with the weight its stage.yaml trained with.
FAMILIES: tuple[tuple[str, str, tuple[tuple[str, str], ...]], ...] = (
    ("joint_limits", "redundancy: joints in the limit band per step", (
        ("recommended_weights/joint_limits_0p25", "weight 0.25"),
        ("recommended/redundancy", None),
        ("recommended_weights/joint_limits_4", "weight 4"),
    )),
    ("smoothness", "smoothing: tanh(mean |qddot|) per step", (
        ("recommended/smoothing", None),
        ("recommended_weights/smoothness_2", "weight 2"),
        ("recommended_weights/smoothness_8", "weight 8"),
    )),
    ("collision", "obstacles: share of steps in collision", (
        ("recommended/obstacles", None),
        ("recommended_weights/collision_20", "weight 20"),
    )),
)


@dataclass
class Curve:
    label: str
    steps: list[int]
    term_per_step: list[float]  # magnitude of the unweighted term per env step
    success: list[float]


def stage_label(stage_dir: Path, term: str) -> str:
    """The label of a recommended stage: the term's reward weight W in its stage.yaml, "weight W (recommended stage)"."""
    import yaml

    stage_yaml = stage_dir / "stage.yaml"
    reward = yaml.safe_load(stage_yaml.read_text()).get("env_options", {}).get("reward", {}) if stage_yaml.is_file() else {}
    weight = reward.get(term)
    return "recommended stage" if weight is None else f"weight {weight:g} (recommended stage)"


def read_curve(progress_csv: Path, term: str, label: str) -> Curve | None:
    """The term per step (sign dropped: a penalty's size) and success rate per logged rollout."""
    if not progress_csv.is_file():
        return None
    steps, values, success = [], [], []
    with progress_csv.open() as f:
        for row in csv.DictReader(f):
            length = float(row["mean_length"]) or 1.0
            steps.append(int(row["timesteps"]))
            values.append(abs(float(row[f"term_{term}"])) / length)
            success.append(float(row["success_rate"]))
    return Curve(label, steps, values, success) if steps else None


def write_figure(runs_root: Path, out_png: Path) -> list[str]:
    """One column per objective (term on top, success below); returns markdown lines, [] if no run."""
    found = []
    for term, title, sources in FAMILIES:
        curves = [
            c for stage, label in sources
            if (c := read_curve(runs_root / stage / "progress.csv", term, label or stage_label(runs_root / stage, term)))
        ]
        if curves:
            found.append((term, title, curves))
    if not found:
        return []
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(found), figsize=(4.6 * len(found), 6.2), squeeze=False, sharex="col")
    lines = ["| objective | run | steps | term per step, first -> last rollout | training success, first -> last |", "|---|---|---|---|---|"]
    for col, (term, title, curves) in enumerate(found):
        top, bottom = axes[0][col], axes[1][col]
        for c in curves:
            top.plot(c.steps, c.term_per_step, label=c.label)
            bottom.plot(c.steps, c.success, label=c.label)
            lines.append(f"| {term} | {c.label} | {c.steps[-1]:,} | {c.term_per_step[0]:.3f} -> {c.term_per_step[-1]:.3f} | "
                         f"{c.success[0]:.2f} -> {c.success[-1]:.2f} |")
        top.set_title(title, fontsize=9)
        top.legend(fontsize=7)
        bottom.set_ylim(-0.02, 1.02)
        bottom.set_xlabel("PPO steps from the base")
        bottom.set_ylabel("training success (sampled)")
    fig.tight_layout()
    out_png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
    return lines
