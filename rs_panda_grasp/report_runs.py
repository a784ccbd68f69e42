"""A run directory as the report reads it: its stages (``stage.yaml``, ``final/``, ``progress.csv``), their roles, its siblings."""

from __future__ import annotations

import csv
import json
import pathlib
from dataclasses import dataclass, field
from typing import Any

import yaml


@dataclass
class Stage:
    """One trained stage on disk."""

    name: str
    path: pathlib.Path
    config: dict[str, Any]
    order: int = 0

    @property
    def final(self) -> pathlib.Path | None:
        final = self.path / "final"
        return final if (final / "model.zip").exists() and (self.path / "DONE").exists() else None

    @property
    def weights(self) -> dict[str, float]:
        return dict((self.config.get("env_options") or {}).get("reward") or {})

    @property
    def env(self) -> str:
        return str(self.config.get("env", ""))

    @property
    def algo(self) -> str:
        return str(self.config.get("algo", "ppo")).lower()

    def trained(self) -> tuple[float, float] | None:
        """(env steps, wall seconds) the stage trained in all, from its last weights' ``checkpoint.json``; None when
        no such record exists (then the last ``progress.csv`` row is all there is, short of the end by up to a row)."""
        last = self.path / "last" / "checkpoint.json"
        if not last.is_file() and self.config.get("select", "last") == "last" and self.final is not None:
            last = self.final / "checkpoint.json"  # select: last keeps the last weights in final/
        if not last.is_file():
            return None
        record = json.loads(last.read_text())
        return float(record["num_timesteps"]), float(record.get("wall_seconds", float("nan")))

    def curve(self) -> list[dict[str, float]]:
        path = self.path / "progress.csv"
        if not path.exists():
            return []
        with path.open() as f:
            rows = []
            for row in csv.DictReader(f):
                try:
                    rows.append({k: float(v) for k, v in row.items() if v not in (None, "")})
                except ValueError:
                    continue
            return rows


@dataclass
class Run:
    name: str
    path: pathlib.Path
    stages: list[Stage] = field(default_factory=list)


def load_run(path: pathlib.Path) -> Run:
    """Every stage directory (one holding ``stage.yaml``) of a run, in training order."""
    run = Run(path.name, path)
    for i, stage_yaml in enumerate(sorted(path.glob("*/stage.yaml"))):
        config = yaml.safe_load(stage_yaml.read_text()) or {}
        order = config.get("index", i)
        run.stages.append(Stage(stage_yaml.parent.name, stage_yaml.parent, config, int(order) if isinstance(order, int) else i))
    run.stages.sort(key=lambda s: s.order)
    return run


def _has_obstacles(task: str) -> bool:
    """Whether the task is an obstacle scene (the paper's, or any object's); an unknown name is not."""
    from rs_panda_grasp.tasks import registered_tasks
    from rs_panda_grasp.tasks.obstacles import ObstacleScene

    cls = registered_tasks().get(task)
    return isinstance(cls, type) and issubclass(cls, ObstacleScene)


def classify(run: Run) -> dict[str, Stage]:
    """Roles of a curriculum's stages: base, redundancy, smoothing, obstacles."""
    roles: dict[str, Stage] = {}
    for stage in run.stages:
        w = stage.weights
        if "base" not in roles and not any(w.get(k, 0) for k in ("joint_limits", "smoothness", "collision")):
            roles["base"] = stage
        elif _has_obstacles(stage.env) and "obstacles" not in roles:
            roles["obstacles"] = stage
        elif w.get("smoothness", 0) and "smoothing" not in roles:
            roles["smoothing"] = stage
        elif w.get("joint_limits", 0) and "redundancy" not in roles:
            roles["redundancy"] = stage
    return roles


def sibling(root: pathlib.Path, key: str, exclude: pathlib.Path) -> Run | None:
    """The sibling run whose name contains ``key``, preferring ``<this run>_...`` names."""
    paths = [p for p in (root.iterdir() if root.exists() else []) if p.is_dir() and key in p.name]
    paths.sort(key=lambda p: (not p.name.startswith(exclude.name + "_"), p.name))
    for path in paths:
        if path.resolve() != exclude.resolve():
            run = load_run(path)
            if run.stages:
                return run
    return None
