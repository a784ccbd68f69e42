"""How far beyond its training distribution a policy holds: success along one axis, one table and plot.

    python -m rs_panda_grasp.envelope POLICY [POLICY ...] --axis KEY VALUE [VALUE ...]
        [--env NAME] [--env-option key=value ...] [--episodes 200] [--seed 424242] [--workers 2]
        [--threshold 0.95] [--out DIR]

KEY is a task option (``joint_noise``, ``object_xy_range``, ``object_offset``...) or a perturbation
(``action_delay``, ``grasp_friction_scale``..., :mod:`rs_panda_grasp.perturbations`); each VALUE is
parsed as YAML (``0.04``, ``[0.12,0.12]``), listed from the nominal cell outward (``joint_noise 0.02
0.04 0.06``, ``grasp_friction_scale 1.0 0.5 0.1``). Every point runs
:func:`rs_panda_grasp.evaluate.evaluate` on the same episode seeds with the ``--env-option`` settings
and the axis key set to that value, so two points differ by the axis alone, and two policies are
compared on the same episodes. The paper's Table 2 is two points of such axes (2% joint noise, +-8 cm);
the envelope says where success falls.

Printed: a markdown table (one row per value, one column per policy: successes, the 95% Wilson
interval over distinct episodes, their count where episodes repeat), each policy's training value of
the key where its stage recorded one, and the last value up to which the policy holds
``--threshold`` (every value before it, in the order given, at or above it too). With ``--out`` each
point's evaluation JSON goes to ``DIR/<policy>/<key>=<value>.json``, plus ``envelope.md`` and
``envelope.png``. A rerun with the same ``--out`` reuses the points already there (an interrupted
sweep goes on where it stopped) and refuses, before anything runs, a point file written with other
settings. A policy's folder is named from the path it resolves to (relative to the working folder
when under it), so ``runs/x/base``, ``runs/x/base/`` and its absolute path are one policy: given twice
they are refused, across reruns they share their points. Every policy, value and option is checked
before the first episode (a mass or friction point needs ``hard_reset=False``); exit status 2 on bad
input.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import re
import sys
import textwrap
from pathlib import Path
from typing import Any

from rs_panda_grasp.evaluate import evaluate
from rs_panda_grasp.points import check_point, evaluation_settings, policy_key, reusable

USAGE_EXIT = 2
#: The success rate a policy must keep (issue 8's bar on R) for the envelope to count a value as held.
DEFAULT_THRESHOLD = 0.95


def axis_kind(key: str) -> str:
    """``"perturbation"`` if ``key`` names a field of :class:`~rs_panda_grasp.perturbations.Perturbations`,
    else ``"env_option"`` (checked against the task when the points are)."""
    from rs_panda_grasp.perturbations import Perturbations

    return "perturbation" if key in Perturbations.names() else "env_option"


def axis_position(value: Any) -> float:
    """Where a value sits on the plot's x axis: the number itself, or a pair's largest magnitude
    (``object_xy_range: [0.12, 0.08]`` -> 0.12)."""
    if isinstance(value, (list, tuple)):
        return max(abs(float(v)) for v in value)
    return float(value)


def value_label(value: Any) -> str:
    """The value as written on the command line, without spaces (``[0.12,0.12]``)."""
    return json.dumps(value, separators=(",", ":"))


def policy_slug(policy: str) -> str:
    """A folder name for a policy spec: ``runs/recommended/seed_1/base`` -> ``runs_recommended_seed_1_base``.
    Made from what the spec names (:func:`~rs_panda_grasp.points.policy_key`; relative to the working
    folder when under it), so two spellings of one checkpoint share one folder and are known as one."""
    key = policy_key(policy)
    if Path(key).is_absolute():
        with contextlib.suppress(ValueError):
            key = str(Path(key).relative_to(Path.cwd().resolve()))
    return re.sub(r"[^A-Za-z0-9.+-]+", "_", key.strip("/")).strip("_") or "policy"


def check_policies(policies: list[str]) -> None:
    """Refuse two spellings of one policy (``runs/x/base`` and ``runs/x/base/``, or a relative and an
    absolute path) and two policies whose point folders would be one: their files would overwrite each other."""
    keys: dict[str, str] = {}
    slugs: dict[str, str] = {}
    for policy in policies:
        key, slug = policy_key(policy), policy_slug(policy)
        if key in keys:
            same = "" if keys[key] == policy else f" (as {keys[key]} and {policy})"
            raise ValueError(f"policy {policy} is given twice{same}")
        if slug in slugs:
            raise ValueError(f"policies {slugs[slug]} and {policy} would share the point folder {slug}: "
                             "give one of them another path (a link or a copy)")
        keys[key], slugs[slug] = policy, policy


def point_path(out: Path, policy: str, key: str, value: Any) -> Path:
    return out / policy_slug(policy) / f"{key}={value_label(value)}.json"


def point_settings(env_options: dict, perturbations: dict, key: str, value: Any) -> tuple[dict, dict]:
    """(env options, perturbations) of one point: the fixed ones with ``key`` set to ``value``."""
    options, perturb = dict(env_options), dict(perturbations)
    (perturb if axis_kind(key) == "perturbation" else options)[key] = value
    return options, perturb


def held_up_to(results: dict[str, dict], values: list[Any], threshold: float) -> Any | None:
    """The last value, in the order given (from the nominal cell outward: larger noise, a wider range,
    less friction), up to which every value's success rate is at least ``threshold``; ``None`` if the
    first already falls short."""
    held = None
    for value in values:
        result = results[value_label(value)]
        if result["distinct_successes"] < threshold * result["distinct_episodes"]:
            break
        held = value
    return held


def table(key: str, values: list[Any], results: dict[str, dict[str, dict]]) -> str:
    """Markdown: one row per value (in the order given), one column per policy (successes/episodes, the 95% interval over
    distinct episodes and, where episodes repeat, how many are distinct)."""
    policies = list(results)
    lines = [f"| {key} | " + " | ".join(f"`{p}`" for p in policies) + " |", "|---|" + "---|" * len(policies)]
    for value in values:
        cells = []
        for policy in policies:
            r = results[policy][value_label(value)]
            lo, hi = r["success_rate_ci95"]
            distinct = "" if r["distinct_episodes"] == r["episodes"] else f", {r['distinct_episodes']} distinct"
            cells.append(f"{r['successes']}/{r['episodes']} ({100 * lo:.0f}-{100 * hi:.0f}%{distinct})")
        lines.append(f"| {value_label(value)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def plot(key: str, values: list[Any], results: dict[str, dict[str, dict]], trained: dict[str, Any], path: Path,
         title: str = "") -> None:
    """Success against the axis, one line and 95% band per policy, a dotted line at each training value."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ordered = sorted(values, key=axis_position)
    xs = [axis_position(v) for v in ordered]
    many = len(results) > 4  # the legend goes beside the axes, not over the lines
    fig, ax = plt.subplots(figsize=(10, 4.2) if many else (6, 3.8))
    for policy, points in results.items():
        rows = [points[value_label(v)] for v in ordered]
        rates = [r["successes"] / r["episodes"] for r in rows]
        bands = [r["success_rate_ci95"] for r in rows]
        (line,) = ax.plot(xs, rates, marker="o", label=policy)
        ax.fill_between(xs, [b[0] for b in bands], [b[1] for b in bands], color=line.get_color(), alpha=0.2)
        if trained.get(policy) is not None:
            ax.axvline(axis_position(trained[policy]), color=line.get_color(), ls=":", lw=1)
    ax.set_xlabel(key + (" (largest half-width)" if any(isinstance(v, (list, tuple)) for v in values) else ""))
    ax.set_ylabel("success (95% interval)")
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, **({"loc": "center left", "bbox_to_anchor": (1.02, 0.5)} if many else {"loc": "lower left"}))
    wrapped = textwrap.fill(title, 95 if many else 70)
    ax.set_title((wrapped + "\n" if title else "") + "dotted: the value the policy trained with", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def envelope(policies: list[str], key: str, values: list[Any], env: str | None, env_options: dict, perturbations: dict,
             episodes: int, seed: int, workers: int | None, out: Path | None,
             log=print) -> tuple[dict[str, dict[str, dict]], dict[str, Any]]:
    """Evaluate every policy at every value of ``key``. Returns (policy -> value label -> evaluation
    result, policy -> the value of ``key`` its stage trained with or ``None``).

    Everything is checked before the first episode: the policies load, every point's options build its
    task, its perturbations parse (a dynamics one with no hard reset), and a point file already in ``out``
    ran with the same settings."""
    from rs_panda_grasp.files import atomic_write_json
    from rs_panda_grasp.policies import check_episode_counts, load

    check_episode_counts(episodes, workers)
    check_policies(policies)
    if not values:
        raise ValueError(f"--axis {key} needs at least one value")
    if len({value_label(v) for v in values}) != len(values):
        raise ValueError(f"--axis {key}: a value is given twice")
    for value in values:
        try:
            axis_position(value)
        except (TypeError, ValueError):
            raise ValueError(f"--axis {key}: {value!r} is not a number or a list of numbers") from None
    probes = {policy: load(policy) for policy in policies}
    built: set[str] = set()
    plan: list[tuple[str, Any, dict, dict, Path | None, dict | None]] = []
    for policy, probe in probes.items():
        for value in values:
            options, perturb = point_settings(env_options, perturbations, key, value)
            try:
                task, resolved, perturb = check_point(probe, env, options, perturb, built)
            except (TypeError, ValueError) as error:
                raise ValueError(f"--axis {key} {value_label(value)} for {policy}: {error}") from None
            path = point_path(out, policy, key, value) if out is not None else None
            expected = evaluation_settings(policy, task, resolved, perturb, seed, episodes)
            plan.append((policy, value, options, perturb, path, reusable(path, expected) if path else None))
    results: dict[str, dict[str, dict]] = {policy: {} for policy in policies}
    for policy, value, options, perturb, path, stored in plan:
        how = "reused"
        if stored is None:
            stored = evaluate(policy, env, options, episodes, seed, workers, perturbations=perturb)
            stored.pop("trace", None)
            if path is not None:
                atomic_write_json(path, stored, make_parents=True)
            how = f"{stored['wall_seconds']:.0f} s"
        results[policy][value_label(value)] = stored
        log(f"{policy}  {key}={value_label(value)}  {stored['successes']}/{stored['episodes']} ({how})")
    trained = {policy: (getattr(probe, "env_options", None) or {}).get(key) for policy, probe in probes.items()}
    return results, trained


def summary(key: str, values: list[Any], results: dict[str, dict[str, dict]], trained: dict[str, Any], threshold: float) -> str:
    lines = []
    for policy, points in results.items():
        held = held_up_to(points, values, threshold)
        at = "not at the smallest value" if held is None else f"up to {key}={value_label(held)}"
        train = "" if trained.get(policy) is None else f" (trained with {key}={value_label(trained[policy])})"
        lines.append(f"- `{policy}` holds {100 * threshold:g}% {at}{train}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    from rs_panda_grasp.files import output_folder
    from rs_panda_grasp.perturbations import Perturbations
    from rs_panda_grasp.policies import HELD_OUT_SEED, add_rollout_arguments, parse_env_options

    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.envelope", description=__doc__.splitlines()[0])
    parser.add_argument("policies", nargs="+", metavar="POLICY", help="checkpoints or built-in policies (as evaluate)")
    parser.add_argument("--axis", nargs="+", required=True, metavar=("KEY", "VALUE"),
                        help="a task option (joint_noise, object_xy_range, object_offset, ...; docs/tasks.md) or a perturbation "
                             f"({', '.join(Perturbations.names())}), then its values (YAML: 0.04, [0.12,0.12])")
    add_rollout_arguments(parser, episodes=200, seed=HELD_OUT_SEED, json_output=False)
    parser.add_argument("--workers", type=int, help="processes (default: min(2, cores))")
    parser.add_argument("--perturb", action="append", metavar="KEY=VALUE", help="a perturbation held at every point, repeatable")
    parser.add_argument("--threshold", type=float, default=DEFAULT_THRESHOLD, help="success rate counted as held (default 0.95)")
    parser.add_argument("--out", type=output_folder, help="write each point's evaluation JSON, envelope.md and envelope.png here")
    args = parser.parse_args(argv)
    try:
        if len(args.axis) < 2:
            raise ValueError("--axis needs a key and at least one value")
        if not 0.0 < args.threshold <= 1.0:
            raise ValueError(f"--threshold must be in (0, 1], got {args.threshold}")
        key = args.axis[0]
        values = [parse_env_options([f"{key}={v}"])[key] for v in args.axis[1:]]
        env_options = parse_env_options(args.env_option)
        perturbations = parse_env_options(args.perturb, what="perturbation")
        if key in env_options or key in perturbations:
            raise ValueError(f"--axis {key} is also fixed by --env-option/--perturb: give it on the axis only")
        results, trained = envelope(args.policies, key, values, args.env, env_options, perturbations, args.episodes,
                                    args.seed, args.workers, args.out)
    except (FileNotFoundError, ValueError, TypeError) as error:
        print(f"error: {error}", file=sys.stderr)
        return USAGE_EXIT
    first = next(iter(next(iter(results.values())).values()))
    fixed = " ".join(f"{k}={value_label(v)}" for k, v in first["env_options"].items()
                     if k not in ("reward", key) and not (k == "scripted_start" and not v))  # no warm start: the rule
    perturbed = " ".join(f"{k}={value_label(v)}" for k, v in perturbations.items())
    cell = f"{first['env']} {fixed}{' perturbed ' + perturbed if perturbed else ''}"
    text = (f"{cell}; {key} varied; {args.episodes} episodes per cell, seeds {args.seed}-"
            f"{args.seed + args.episodes - 1}, the same in every cell\n\n"
            f"{table(key, values, results)}\n\n{summary(key, values, results, trained, args.threshold)}\n")
    print("\n" + text)
    if args.out is not None:
        from rs_panda_grasp.files import atomic_write_text

        atomic_write_text(args.out / "envelope.md", text)
        plot(key, values, results, trained, args.out / "envelope.png", f"{cell}; {args.episodes} episodes a point")
    return 0


if __name__ == "__main__":
    sys.exit(main())
