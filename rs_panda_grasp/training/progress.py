"""The learning curve: ``progress.csv`` (one row per ``log_every`` steps) and its tensorboard scalars.

SB3's own CSV logger writes its keys when they appear and per ``log_interval`` of rollouts; this
file's columns are fixed (:data:`CSV_COLUMNS`) and its rows come every ``log_every`` steps from the
finished episodes' statistics, so a resumed stage can trim and append to it.
"""

from __future__ import annotations

import csv
import io
import time
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from rs_panda_grasp.files import atomic_write_text
from rs_panda_grasp.rewards import TERM_NAMES

CSV_COLUMNS = (
    "timesteps",
    "wall_seconds",
    "episodes",
    "mean_return",
    "success_rate",
    "mean_success_steps",
    "mean_length",
    *(f"term_{name}" for name in TERM_NAMES),
    # Episodes that began at the task's own initial state (not a scripted_start warm start) and
    # their success rate: with a reverse curriculum, the number that predicts evaluation from q0.
    "q0_episodes",
    "q0_success_rate",
)


class LearningCurve(BaseCallback):
    """Aggregates finished episodes into progress.csv rows and tensorboard scalars every ``log_every`` steps."""

    def __init__(self, csv_path: Path, log_every: int, wall_offset: float) -> None:
        super().__init__()
        self.csv_path = csv_path
        self.log_every = log_every
        self.wall_offset = wall_offset
        self.latest: dict[str, float] = {}
        self._episodes: list[dict[str, Any]] = []
        self._next_row = 0

    @property
    def wall_seconds(self) -> float:
        return self.wall_offset + time.perf_counter() - self._t0

    def _on_training_start(self) -> None:
        self._t0 = time.perf_counter()
        self._next_row = self.num_timesteps + self.log_every
        if not self.csv_path.exists():
            with open(self.csv_path, "w", newline="") as fh:
                csv.writer(fh).writerow(CSV_COLUMNS)

    def _on_step(self) -> bool:
        dones = self.locals["dones"]
        if dones.any():
            infos = self.locals["infos"]
            self._episodes.extend(infos[i]["episode_stats"] for i in np.flatnonzero(dones))
        if self.num_timesteps >= self._next_row and self._episodes:
            self._write_row()
        return True

    def _write_row(self) -> None:
        eps, n = self._episodes, len(self._episodes)
        row = {
            "timesteps": self.num_timesteps,
            "wall_seconds": round(self.wall_seconds, 2),
            "episodes": n,
            "mean_return": sum(e["return"] for e in eps) / n,
            "success_rate": sum(e["success"] for e in eps) / n,
            "mean_success_steps": sum(e["success_steps"] for e in eps) / n,
            "mean_length": sum(e["length"] for e in eps) / n,
        }
        for name in TERM_NAMES:
            row[f"term_{name}"] = sum(e["terms"].get(name, 0.0) for e in eps) / n
        from_q0 = [e for e in eps if e["from_q0"]]
        row["q0_episodes"] = len(from_q0)
        row["q0_success_rate"] = sum(e["success"] for e in from_q0) / len(from_q0) if from_q0 else float("nan")
        with open(self.csv_path, "a", newline="") as fh:
            csv.writer(fh).writerow([row[c] if isinstance(row[c], int) else f"{row[c]:.6g}" for c in CSV_COLUMNS])
        for key in CSV_COLUMNS[2:]:
            self.logger.record(f"grasp/{key}", row[key])
        self.latest = row
        self._episodes = []
        self._next_row = (self.num_timesteps // self.log_every + 1) * self.log_every


def trim_csv(csv_path: Path, max_timesteps: int) -> None:
    """Drop learning-curve rows written after the checkpoint being resumed (and any torn last line)."""
    if not csv_path.is_file():
        return
    kept = [CSV_COLUMNS]
    with open(csv_path, newline="") as fh:
        for row in list(csv.reader(fh))[1:]:
            if len(row) == len(CSV_COLUMNS) and row[0].isdigit() and int(row[0]) <= max_timesteps:
                kept.append(row)
    buf = io.StringIO()
    csv.writer(buf).writerows(kept)
    atomic_write_text(csv_path, buf.getvalue())
