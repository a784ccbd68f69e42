"""DAgger's progress, saved after every round so that an interrupted stage resumes at its next round.

Why: the recommended base spends ~550 s in DAgger (800 episodes) before PPO writes its first
checkpoint; a Ctrl-C or a killed session there used to cost every round. What is saved is all
that the next round reads, so the resumed pretraining ends with the same policy, to the bit, as
one never interrupted (tests/test_robust_training.py):

    <stage>/pretrain_rounds/round_<r>/
        dataset.npz   every labelled state so far, the last round's returns
        state.pt      the policy's weights, VecNormalize's observation statistics, numpy's and torch's
                      generator states
        progress.json the rounds' records, counters, the starts still to revisit, wall seconds

Each round is written whole under a temporary name and renamed (rs_panda_grasp/files.py); the
older round is deleted after. The folder goes once the stage's ``checkpoints/step_0`` (the clone)
exists. SAC's pretraining (training/pretrain_sac.py) saves its rounds the same way, with every episode whole
(the replay buffer takes their transitions) and the actor as its backend snapshots it.
"""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass, field
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch as th

from rs_panda_grasp.files import atomic_dir, remove_leftovers
from rs_panda_grasp.training.dagger_episodes import Episode

#: The folder of a stage that holds the latest finished round.
FOLDER = "pretrain_rounds"


class DaggerRoundError(ValueError):
    """A saved round that cannot be read back (the message says what to remove)."""


@dataclass
class DaggerProgress:
    """What DAgger has done when a round ends; ``next_round`` is the one to run next."""

    next_round: int = 0
    rounds: list[dict[str, Any]] = field(default_factory=list)
    env_steps: int = 0
    episodes: int = 0
    fresh: int = 0
    failed: list[int] = field(default_factory=list)
    wall_seconds: float = 0.0
    observations: list[np.ndarray] = field(default_factory=list)
    labels: list[np.ndarray] = field(default_factory=list)
    last_round_obs: list[np.ndarray] = field(default_factory=list)
    last_round_returns: list[np.ndarray] = field(default_factory=list)


def _joined(parts: list[np.ndarray], width: int) -> np.ndarray:
    return np.concatenate(parts) if parts else np.zeros((0, width), dtype=np.float32)


def _write_round(folder: Path, next_round: int, arrays: dict[str, np.ndarray], state: dict[str, Any], meta: dict[str, Any]) -> None:
    """Write one round whole (temporary name, then renamed) as ``round_<next_round - 1>``; delete the older."""
    folder.mkdir(exist_ok=True)
    remove_leftovers(folder)

    def fill(tmp: Path) -> None:
        np.savez(tmp / "dataset.npz", **arrays)
        th.save(state, tmp / "state.pt")
        (tmp / "progress.json").write_text(json.dumps(meta, indent=2) + "\n")

    target = folder / f"round_{next_round - 1}"
    shutil.rmtree(target, ignore_errors=True)  # only a round saved and then not resumed from can be there
    atomic_dir(target, fill)
    for older in folder.glob("round_*"):
        if older != target:
            shutil.rmtree(older)


def _read_round(folder: Path, algorithm: str, restore: Callable[[dict, dict, dict], Any]) -> Any:
    """``restore(meta, state, arrays)`` of the latest saved round, or None when none is; damage is a DaggerRoundError."""
    saved = latest_round(folder) if folder.is_dir() else None
    if saved is None:
        return None
    try:
        meta = json.loads((saved / "progress.json").read_text())
        if meta.get("algorithm", "ppo") != algorithm:
            raise ValueError(f"saved by a {meta.get('algorithm', 'ppo')} stage's DAgger, this stage is {algorithm}")
        state = th.load(saved / "state.pt", weights_only=False)
        with np.load(saved / "dataset.npz") as data:
            arrays = {k: data[k] for k in data.files}
        return restore(meta, state, arrays)
    except Exception as error:  # noqa: BLE001 - any damage means the same thing here
        raise DaggerRoundError(f"{saved}: damaged DAgger round ({type(error).__name__}: {error}); "
                               f"remove {folder} to run the rounds again") from error


def _statistics(vecnorm: Any) -> dict[str, Any]:
    return {"obs_mean": vecnorm.obs_rms.mean, "obs_var": vecnorm.obs_rms.var, "obs_count": vecnorm.obs_rms.count}


def _restore_common(state: dict[str, Any], vecnorm: Any, rng: np.random.Generator) -> None:
    vecnorm.obs_rms.mean, vecnorm.obs_rms.var, vecnorm.obs_rms.count = state["obs_mean"], state["obs_var"], state["obs_count"]
    rng.bit_generator.state = state["numpy_rng"]
    th.set_rng_state(state["torch_rng"])


def save_round(folder: Path, progress: DaggerProgress, policy: Any, vecnorm: Any, rng: np.random.Generator) -> None:
    """Write ``progress`` (and the policy, statistics and generators it goes with) as the latest round."""
    obs_width = progress.observations[0].shape[1] if progress.observations else 0
    arrays = {"observations": _joined(progress.observations, obs_width),
              "labels": _joined(progress.labels, progress.labels[0].shape[1] if progress.labels else 0),
              "last_round_obs": _joined(progress.last_round_obs, obs_width),
              "last_round_returns": np.concatenate(progress.last_round_returns) if progress.last_round_returns else np.zeros(0, np.float32)}
    state = {"policy": policy.state_dict(), **_statistics(vecnorm), "numpy_rng": rng.bit_generator.state, "torch_rng": th.get_rng_state()}
    meta = {"algorithm": "ppo", "next_round": progress.next_round, "rounds": progress.rounds, "env_steps": progress.env_steps,
            "episodes": progress.episodes, "fresh": progress.fresh, "failed": progress.failed, "wall_seconds": progress.wall_seconds}
    _write_round(folder, progress.next_round, arrays, state, meta)


def latest_round(folder: Path) -> Path | None:
    """The newest complete round saved in ``folder``, or None."""
    rounds = [p for p in folder.glob("round_*") if p.name[6:].isdigit() and (p / "progress.json").is_file()]
    return max(rounds, key=lambda p: int(p.name[6:])) if rounds else None


def load_round(folder: Path, policy: Any, vecnorm: Any, rng: np.random.Generator) -> DaggerProgress | None:
    """Restore the latest saved round into ``policy``, ``vecnorm`` and ``rng``; None when none is saved."""

    def restore(meta: dict, state: dict, arrays: dict) -> DaggerProgress:
        progress = DaggerProgress(
            next_round=meta["next_round"], rounds=meta["rounds"], env_steps=meta["env_steps"], episodes=meta["episodes"],
            fresh=meta["fresh"], failed=meta["failed"], wall_seconds=meta["wall_seconds"],
            observations=[arrays["observations"]], labels=[arrays["labels"]],
            last_round_obs=[arrays["last_round_obs"]], last_round_returns=[arrays["last_round_returns"]],
        )
        policy.load_state_dict(state["policy"])
        _restore_common(state, vecnorm, rng)
        return progress

    return _read_round(folder, "ppo", restore)


@dataclass
class SacDaggerProgress:
    """What SAC's DAgger has done when a round ends: every episode is kept whole (the replay buffer takes them all)."""

    next_round: int = 0
    rounds: list[dict[str, Any]] = field(default_factory=list)
    env_steps: int = 0
    wall_seconds: float = 0.0
    episodes: list[Episode] = field(default_factory=list)


def save_sac_round(folder: Path, progress: SacDaggerProgress, actor_state: Any, vecnorm: Any, rng: np.random.Generator) -> None:
    """Write SAC's ``progress``, the actor's ``actor_state`` (the backend's snapshot) and the generators as the latest round."""
    e = progress.episodes
    arrays = {"obs": np.concatenate([x.obs for x in e]), "labels": np.concatenate([x.labels for x in e]),
              "returns": np.concatenate([x.returns for x in e]), "actions": np.concatenate([x.actions for x in e]),
              "rewards": np.concatenate([x.rewards for x in e]), "final_obs": np.stack([x.final_obs for x in e]),
              "lengths": np.array([len(x.obs) for x in e]), "success": np.array([x.success for x in e]),
              "terminated": np.array([x.terminated for x in e])}
    state = {"actor": actor_state, **_statistics(vecnorm), "numpy_rng": rng.bit_generator.state, "torch_rng": th.get_rng_state()}
    meta = {"algorithm": "sac", "next_round": progress.next_round, "rounds": progress.rounds, "env_steps": progress.env_steps,
            "wall_seconds": progress.wall_seconds}
    _write_round(folder, progress.next_round, arrays, state, meta)


def load_sac_round(folder: Path, restore_actor: Callable[[Any], None], vecnorm: Any, rng: np.random.Generator) -> SacDaggerProgress | None:
    """Restore SAC's latest saved round (the actor through ``restore_actor``); None when none is saved."""

    def restore(meta: dict, state: dict, arrays: dict) -> SacDaggerProgress:
        ends = np.cumsum(arrays["lengths"])[:-1]
        split = {k: np.split(arrays[k], ends) for k in ("obs", "labels", "returns", "actions", "rewards")}
        episodes = [Episode(obs=split["obs"][i], labels=split["labels"][i], returns=split["returns"][i], success=bool(arrays["success"][i]),
                            actions=split["actions"][i], rewards=split["rewards"][i], final_obs=arrays["final_obs"][i],
                            terminated=bool(arrays["terminated"][i])) for i in range(len(arrays["lengths"]))]
        restore_actor(state["actor"])
        _restore_common(state, vecnorm, rng)
        return SacDaggerProgress(meta["next_round"], meta["rounds"], meta["env_steps"], meta["wall_seconds"], episodes)

    return _read_round(folder, "sac", restore)
