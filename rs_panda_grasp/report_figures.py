"""The report's figures: learning curves (chained over a curriculum's stages), joint-limit bars, traces."""

from __future__ import annotations

import math
import pathlib
from typing import Any


def curve_columns(rows: list[dict[str, float]]) -> tuple[str | None, str | None, str | None, str | None]:
    """(timesteps, wall seconds, mean return, success rate) column names of a progress.csv."""
    if not rows:
        return None, None, None, None
    keys = list(rows[0])

    def pick(*needles: str) -> str | None:
        for needle in needles:
            for k in keys:
                if needle in k.lower():
                    return k
        return None

    return pick("timestep", "steps"), pick("wall", "time", "sec"), pick("return", "reward"), pick("success_rate", "success")


def plot_curves(curves: dict[str, list[dict[str, float]]], path: pathlib.Path, x: str) -> bool:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    drawn = False
    for label, rows in curves.items():
        cs, cw, cr, cu = curve_columns(rows)
        cx = cs if x == "steps" else cw
        if not rows or cx is None:
            continue
        xs = [r.get(cx, math.nan) + r.get("_offset_" + x, 0.0) for r in rows]
        style = dict(label=label, marker="o" if len(rows) < 30 else None, ms=3)
        if cr:
            axes[0].plot(xs, [r.get(cr, math.nan) for r in rows], **style)
        if cu:
            line = axes[1].plot(xs, [r.get(cu, math.nan) for r in rows], **style)[0]
            q0 = [r.get("q0_success_rate", math.nan) for r in rows]
            if any(not math.isnan(v) for v in q0) and any(r.get("q0_episodes", 0) != r.get("episodes", 0) for r in rows):
                # warm-started training: the success of episodes that began at q0 is the one evaluation sees
                axes[1].plot(xs, q0, ls="--", color=line.get_color(), label=f"{label}, from q0", ms=3)
        drawn = True
    for ax, title in zip(axes, ("mean episode return", "training success rate")):
        ax.set_xlabel("environment steps" if x == "steps" else "wall-clock seconds")
        ax.set_title(title)
        ax.grid(alpha=0.3)
        if drawn:
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return drawn


def chained_curves(run: Any) -> dict[str, list[dict[str, float]]]:
    """A curriculum's stage curves laid end to end (steps and wall-clock), as in the paper's Fig. 3."""
    out: dict[str, list[dict[str, float]]] = {}
    steps_offset = wall_offset = 0.0
    for stage in run.stages:
        rows = stage.curve()
        cs, cw, _, _ = curve_columns(rows)
        for r in rows:
            r["_offset_steps"], r["_offset_wall"] = steps_offset, wall_offset
        # a stage still training (no DONE) is drawn as far as it got, and labelled so
        unfinished = "" if stage.final else ", unfinished"
        out[f"{run.name}/{stage.name} ({stage.algo}{unfinished})"] = rows
        trained = stage.trained()  # the next stage starts where this one ended, not at its last logged row
        if trained is not None:
            steps_offset += trained[0]
            wall_offset += trained[1] if trained[1] == trained[1] else (max(r[cw] for r in rows) if rows and cw else 0.0)
        else:
            steps_offset += max(r[cs] for r in rows) if rows and cs else 0.0
            wall_offset += max(r[cw] for r in rows) if rows and cw else 0.0
    return out


def plot_bars(values: dict[str, list[float]], path: pathlib.Path, ylabel: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(7, 3.4))
    width = 0.8 / max(1, len(values))
    for i, (label, ys) in enumerate(values.items()):
        ax.bar(np.arange(1, 8) + (i - (len(values) - 1) / 2) * width, ys, width, label=label)
    ax.set_xlabel("joint")
    ax.set_ylabel(ylabel)
    ax.set_xticks(range(1, 8))
    ax.legend()
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_traces(traces: dict[str, Any], key: str, path: pathlib.Path, ylabel: str, dt: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(traces), figsize=(5 * len(traces), 3.4), sharey=True, squeeze=False)
    for ax, (label, trace) in zip(axes[0], traces.items()):
        data = trace[key]
        for j in range(data.shape[1]):
            ax.plot([dt * (t + 1) for t in range(data.shape[0])], data[:, j], label=f"joint {j + 1}", lw=1)
        ax.set_title(label)
        ax.set_xlabel("time (s)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(ylabel)
    axes[0][-1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_success(curves: dict[str, list[dict[str, float]]], path: pathlib.Path, ylabel: str) -> bool:
    """Smoothed success curves (``timesteps``, ``wall_seconds``, ``success``) against steps and against wall-clock."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), sharey=True)
    drawn = False
    for label, points in curves.items():
        if not points:
            continue
        for ax, x in zip(axes, ("timesteps", "wall_seconds")):
            ax.plot([p[x] for p in points], [p["success"] for p in points], label=label)
        drawn = True
    for ax, xlabel in zip(axes, ("environment steps", "wall-clock seconds")):
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
        ax.set_ylim(-0.02, 1.02)
    axes[0].set_ylabel(ylabel, fontsize=8)
    if drawn:
        axes[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return drawn
