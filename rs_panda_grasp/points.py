"""One evaluation of a sweep (a stress condition, an envelope point), checked before anything runs and kept in ``--out``.

``stress`` and ``envelope`` run :func:`rs_panda_grasp.evaluate.evaluate` many times and store each
result as a JSON file. Two things must hold before the first episode, or a long sweep fails or lies
half way: every point's settings are valid (:func:`check_point`: its task options build, its
perturbations parse, a dynamics perturbation meets no hard reset), and a file already in ``--out``
either ran with exactly these settings (reused: an interrupted sweep goes on) or is refused
(:func:`reusable`), never overwritten or mixed with this run's. Policies are compared by what they
name (:func:`policy_key`), so ``runs/x/base``, ``runs/x/base/`` and its absolute path are one policy.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

#: The settings a reused point file must match (the rest of an evaluation's JSON is its outcome).
SETTINGS = ("checkpoint", "env", "env_options", "perturbations", "seed", "episodes")


def policy_key(spec: str) -> str:
    """What a policy spec names: a built-in as written, a path resolved (trailing slash, ``./``, relative
    or absolute: one key). :func:`rs_panda_grasp.policies.load` reads built-in names before paths, so do we."""
    from rs_panda_grasp.policies import BUILTIN

    if spec in BUILTIN or spec.startswith("teacher:"):
        return spec
    return str(Path(spec).resolve())


def settings_json(value: Any) -> str:
    """One canonical text for a setting as it reads back from JSON (tuples as lists, keys sorted)."""
    return json.dumps(json.loads(json.dumps(value, default=str)), sort_keys=True)


def _setting(settings: dict[str, Any], key: str) -> str:
    value = settings.get(key)
    if key == "checkpoint" and isinstance(value, str):
        value = policy_key(value)
    return settings_json(value)


def evaluation_settings(policy: str, env: str, env_options: dict, perturbations: dict, seed: int, episodes: int) -> dict:
    """The :data:`SETTINGS` of one evaluation, as :func:`rs_panda_grasp.evaluate.evaluate` records them."""
    return {"checkpoint": policy, "env": env, "env_options": env_options, "perturbations": perturbations,
            "seed": seed, "episodes": episodes}


def check_point(probe: Any, env: str | None, env_options: dict, perturbations: dict,
                built: set[str] | None = None) -> tuple[str, dict[str, Any], dict[str, Any]]:
    """(task, resolved options, perturbations as recorded) of one point of the loaded policy ``probe``;
    ``ValueError`` with the reason if it cannot run. ``built`` remembers which option sets already built
    their task (building one costs seconds), so a sweep builds each once."""
    from rs_panda_grasp.evaluate import episode_task
    from rs_panda_grasp.perturbations import Perturbations
    from rs_panda_grasp.training.config import check_env_options

    task, resolved = episode_task(probe, env, env_options)
    parsed = Perturbations.parse(perturbations)
    parsed.check_hard_reset(bool(resolved.get("hard_reset", False)))
    key = settings_json([task, resolved])
    if built is None or key not in built:
        problem = check_env_options(task, resolved)
        if problem is not None:
            raise ValueError(problem)
        if built is not None:
            built.add(key)
    return task, resolved, parsed.as_dict()


def reusable(path: Path, expected: dict[str, Any]) -> dict | None:
    """The evaluation stored at ``path`` if it ran with ``expected``'s settings (:data:`SETTINGS`);
    ``None`` if there is none; ``ValueError`` naming what differs if it ran otherwise (it is kept)."""
    if not path.is_file():
        return None
    try:
        stored = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ValueError(f"{path} is not a readable evaluation JSON ({error}); choose another --out or remove it") from None
    if not isinstance(stored, dict):
        raise ValueError(f"{path} is not an evaluation JSON; choose another --out or remove it")
    differs = [k for k in SETTINGS if _setting(stored, k) != _setting(expected, k)]
    if differs:
        raise ValueError(f"{path} was evaluated with other settings ({', '.join(differs)}); "
                         "choose another --out or remove it")
    return stored
