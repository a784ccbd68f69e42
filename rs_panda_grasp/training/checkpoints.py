"""Checkpoint folders: their names, writing one atomically, finding and loading one.

A checkpoint is a folder holding ``model.zip`` (SB3), ``vecnormalize.pkl``, ``checkpoint.json``
(num_timesteps, wall seconds) and, for SAC, ``replay_buffer.pkl``: ``checkpoints/step_<N>/``,
``final/`` or ``last/`` of a stage folder, whose ``stage.yaml`` says which algorithm and env made it.
"""

from __future__ import annotations

import json
import pickle
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from rs_panda_grasp.files import atomic_dir
from rs_panda_grasp.training.algorithms import ALGORITHMS, algorithm_class, uses_sbx

_STEP_NAME = re.compile(r"step_([0-9]+)")


class CheckpointError(ValueError):
    """A path that does not hold a complete checkpoint (message says what is missing). A ValueError, so
    that every command-line tool reports it as a bad argument, in one line, instead of a traceback."""


@dataclass(frozen=True)
class Checkpoint:
    """A complete checkpoint folder and the stage config that produced it."""

    directory: Path
    model_path: Path
    vecnormalize_path: Path | None
    stage_config: dict[str, Any]
    num_timesteps: int | None
    wall_seconds: float


def step_folder(stage_dir: Path, num_timesteps: int) -> Path:
    """``<stage>/checkpoints/step_<N>``: where the checkpoint at ``num_timesteps`` goes."""
    return stage_dir / "checkpoints" / f"step_{num_timesteps}"


def step_of(path: Path) -> int | None:
    """N of a ``step_<N>`` folder name; None for any other name (``.tmp-...`` included)."""
    match = _STEP_NAME.fullmatch(path.name)
    return int(match.group(1)) if match else None


def step_checkpoints(stage_dir: Path) -> list[Path]:
    """The stage's complete ``checkpoints/step_N`` folders, by N (temporary folders never count)."""
    steps = [p for p in (stage_dir / "checkpoints").glob("step_*") if step_of(p) is not None and (p / "model.zip").is_file()]
    return sorted(steps, key=step_of)


def latest_checkpoint(stage_dir: Path) -> Path | None:
    """The complete ``checkpoints/step_N`` with the largest N."""
    steps = step_checkpoints(stage_dir)
    return steps[-1] if steps else None


def _stage_dir_of(directory: Path) -> Path:
    if directory.name in ("final", "last"):
        return directory.parent
    if step_of(directory) is not None and directory.parent.name == "checkpoints":
        return directory.parent.parent
    return directory


def resolve_checkpoint(path: str | Path) -> Checkpoint:
    """Find the checkpoint meant by a stage folder (its final/ or else its latest step), a
    ``final/`` or ``step_N/`` folder, or a ``model.zip`` path."""
    path = Path(path)
    if path.is_file():
        if path.suffix != ".zip":
            raise CheckpointError(f"{path} is not a model.zip")
        directory = path.parent
        model_path = path
    elif path.is_dir():
        directory = path
        if (path / "stage.yaml").is_file() and not (path / "model.zip").exists():
            if (path / "final" / "model.zip").is_file():
                directory = path / "final"
            else:
                directory = latest_checkpoint(path) or path
        model_path = directory / "model.zip"
        if not model_path.is_file():
            if directory == path and (path / "stage.yaml").is_file():
                raise CheckpointError(
                    f"{path}: a stage folder without weights: no final/model.zip, no checkpoints/step_N/model.zip "
                    "and no model.zip (a copy of a run's records, such as the ones under docs/results/, holds none)")
            stages = sorted(p.name for p in path.iterdir() if (p / "stage.yaml").is_file())
            if stages:  # a run folder: its stages are what can be loaded
                raise CheckpointError(f"{path}: a run folder, not a stage; name one of its stages: "
                                      + ", ".join(str(path / name) for name in stages))
            raise CheckpointError(f"{path}: no model.zip (looked for {model_path})")
    else:
        raise CheckpointError(f"{path}: no such file or folder")
    stage_file = _stage_dir_of(directory) / "stage.yaml"
    if not stage_file.is_file():
        raise CheckpointError(f"{path}: no stage.yaml (looked for {stage_file}); cannot tell the algorithm or env")
    try:
        stage_config = yaml.safe_load(stage_file.read_text())
    except (yaml.YAMLError, UnicodeDecodeError) as error:
        raise CheckpointError(f"{stage_file}: not readable YAML ({_first_line(error)})") from None
    vecnormalize = directory / "vecnormalize.pkl"
    meta_file = directory / "checkpoint.json"
    meta = json.loads(meta_file.read_text()) if meta_file.is_file() else {}
    return Checkpoint(
        directory=directory,
        model_path=model_path,
        vecnormalize_path=vecnormalize if vecnormalize.is_file() else None,
        stage_config=stage_config,
        num_timesteps=meta.get("num_timesteps"),
        wall_seconds=float(meta.get("wall_seconds", 0.0)),
    )


def load_policy(path: str | Path, device: str = "cpu") -> tuple[Any, Any, dict[str, Any]]:
    """Load a trained model for evaluation or video: (model, normalisation stats or None, stage config).

    ``path`` is a stage folder (its ``final/``, else its latest checkpoint), a ``final/`` or
    ``checkpoints/step_N/`` folder, or a ``model.zip``. The VecNormalize comes unpickled without
    an env, frozen (``training=False``); use ``vecnorm.normalize_obs(obs)`` on raw 46-dim states
    before ``model.predict``, or ``vecnorm.set_venv(venv)`` to wrap a VecEnv. (SB3's
    ``VecNormalize.load`` needs a VecEnv to wrap, which evaluation on one task does not have.)
    """
    ckpt = resolve_checkpoint(path)
    algo = ckpt.stage_config.get("algo")
    if algo not in ALGORITHMS:
        raise CheckpointError(f"{path}: stage.yaml names unknown algo {algo!r}")
    try:
        if uses_sbx(ckpt.stage_config):
            from rs_panda_grasp.training.sac_sbx import load_sbx

            model = load_sbx(ckpt.model_path)  # JAX picks its own device
        else:
            model = algorithm_class(algo).load(str(ckpt.model_path), device=device)
    except Exception as error:  # SB3 and zipfile raise many kinds for a truncated or foreign file
        raise CheckpointError(f"{ckpt.model_path}: cannot be loaded as a {algo} model ({_first_line(error)})") from error
    vecnorm = None
    if ckpt.vecnormalize_path is not None:
        try:
            with open(ckpt.vecnormalize_path, "rb") as fh:
                vecnorm = pickle.load(fh)
            vecnorm.training = False
        except Exception as error:  # unpickling a damaged file fails in many ways
            raise CheckpointError(f"{ckpt.vecnormalize_path}: cannot be loaded as SB3 VecNormalize statistics "
                                  f"({_first_line(error)})") from error
    return model, vecnorm, ckpt.stage_config


def _first_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return f"{type(error).__name__}: {text[0]}" if text else type(error).__name__


#: The instance attribute models.act_from_the_first_step sets on a SAC model; a checkpoint leaves it out
#: (it holds the model itself), and the stage sets it again on resume.
ACTING_OVERRIDE = "_sample_action"


def save_checkpoint(model: Any, vecnorm: Any, directory: Path, wall_seconds: float, replay_buffer: bool) -> None:
    """Write model, statistics and metadata (and SAC's replay buffer) as one atomic folder."""

    def fill(tmp: Path) -> None:
        model.save(tmp / "model.zip", exclude=[ACTING_OVERRIDE])
        vecnorm.save(str(tmp / "vecnormalize.pkl"))
        if replay_buffer:
            model.save_replay_buffer(tmp / "replay_buffer.pkl")
        meta = {"num_timesteps": int(model.num_timesteps), "wall_seconds": round(wall_seconds, 3)}
        (tmp / "checkpoint.json").write_text(json.dumps(meta) + "\n")

    atomic_dir(directory, fill)


def reselect_problem(select: str, stage_dir: Path) -> str | None:
    """Why ``--reselect`` cannot choose the stage's ``final/`` again (None: it can); ``--check --reselect`` asks it too."""
    if not (stage_dir / "DONE").is_file():
        return f"{stage_dir}: not finished (no DONE): run the stage instead"
    if select != "best":
        return f"{stage_dir}: --reselect needs select: best in the config (it has {select!r})"
    if not step_checkpoints(stage_dir):
        return f"{stage_dir}: no checkpoints/step_* kept, nothing to choose from"
    before = yaml.safe_load((stage_dir / "stage.yaml").read_text())
    if not (stage_dir / "last" / "model.zip").is_file() and before.get("select", "last") != "last":
        return f"{stage_dir}: no last/ and final/ is a selected copy: the last weights are not kept"
    if (stage_dir / "previous_selection").exists():
        return f"{stage_dir / 'previous_selection'} exists: a stage is reselected once; move it away first"
    return None
