"""A policy's success under each departure a real cell brings, one table: is it ready to leave simulation?

    python -m rs_panda_grasp.stress POLICY [--env NAME] [--env-option key=value ...] [--episodes 200]
        [--seed 424242] [--workers 2] [--conditions NAME ...] [--out DIR]

Runs :func:`rs_panda_grasp.evaluate.evaluate` once per condition of :data:`CONDITIONS` (the
unperturbed cell first, then one perturbation at a time, :mod:`rs_panda_grasp.perturbations`), all
on the same episode seeds, so every row differs from the first by its perturbation alone. Prints a
markdown table (successes, 95% Wilson interval, the change against the unperturbed row, how the
failures failed and, on a mixed scene, each object's successes) and, with ``--out``, writes each
condition's evaluation JSON and ``stress.md`` there.

Every condition is checked before the first runs (a mass or friction condition needs
``hard_reset=False``). A folder given to ``--out`` holds one run's settings (policy, task, options,
seed, episodes): a rerun with the same settings reuses the conditions already there and runs the
rest (an interrupted run goes on where it stopped; ``stress.md`` then shows every condition the
folder holds), a rerun with other settings is refused before anything runs, naming the file and
what differs. Exit status 2 on bad input, before anything runs.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from rs_panda_grasp.evaluate import FAILURE_KINDS, evaluate
from rs_panda_grasp.points import check_point, evaluation_settings, reusable

#: The standard conditions, each one perturbation (name -> options). The latencies are 1, 2 and 5
#: policy steps (4, 8, 20 ms); a wired camera gives millimetres of jitter and a calibration
#: error of a centimetre; the Panda's differentiated encoder velocities ~0.05 rad/s of noise; a
#: payload 2-4x the 6 cm cube's 0.216 kg; pads a tenth as grippy.
CONDITIONS: dict[str, dict[str, Any]] = {
    "none": {},
    "delay_4ms": {"action_delay": 1},
    "delay_8ms": {"action_delay": 2},
    "delay_20ms": {"action_delay": 5},
    "object_jitter_2mm": {"object_position_noise": 0.002},
    "object_jitter_5mm": {"object_position_noise": 0.005},
    "object_offset_5mm": {"object_position_bias": 0.005},
    "object_offset_10mm": {"object_position_bias": 0.01},
    "velocity_noise_0.05": {"joint_velocity_noise": 0.05},
    "mass_x2": {"object_mass_scale": 2.0},
    "mass_x4": {"object_mass_scale": 4.0},
    "friction_x0.1": {"grasp_friction_scale": 0.1},
}


def _failures(result: dict) -> str:
    counts = result.get("failures") or {}
    return ", ".join(f"{kind.replace('_', ' ')} {counts[kind]}" for kind in FAILURE_KINDS if counts.get(kind)) or "-"


def _per_object(result: dict) -> str:
    rows = result.get("per_object") or {}
    return ", ".join(f"{name} {row['successes']}/{row['episodes']}" for name, row in rows.items()) or "-"


def table(results: dict[str, dict]) -> str:
    """Markdown: one row per condition, the change in successes against the ``none`` row; on a mixed
    scene a last column with each object's successes (which object a perturbation costs)."""
    base = results.get("none")
    mixed = any("per_object" in r for r in results.values())
    lines = ["| condition | perturbation | success | 95% CI | vs none | failures |" + (" per object |" if mixed else ""),
             "|---|---|---|---|---|---|" + ("---|" if mixed else "")]
    for name, r in results.items():
        lo, hi = r["success_rate_ci95"]
        delta = "" if base is None or name == "none" else f"{r['successes'] - base['successes']:+d}"
        spec = ", ".join(f"{k}={v}" for k, v in r["perturbations"].items()) or "-"
        lines.append(f"| {name} | {spec} | {r['successes']}/{r['episodes']} | {100 * lo:.0f}-{100 * hi:.0f}% | {delta} | "
                     f"{_failures(r)} |" + (f" {_per_object(r)} |" if mixed else ""))
    return "\n".join(lines)


def stress(policy: str, env: str | None, env_options: dict, episodes: int, seed: int, workers: int | None,
           conditions: list[str], out: Path | None, log=print) -> dict[str, dict]:
    """Evaluate ``policy`` under each named condition; returns condition -> evaluation result.

    Every condition is checked before the first runs. With ``out``, a condition's file already there
    from a run with these settings is reused (an interrupted run goes on where it stopped), one from
    other settings is refused before anything runs (``ValueError``, it is kept), and the result also
    holds, after this run's conditions, the other conditions ``out`` holds: a folder is one run's
    settings, its table never mixes two."""
    from rs_panda_grasp.files import atomic_write_json
    from rs_panda_grasp.perturbations import Perturbations
    from rs_panda_grasp.policies import check_episode_counts, load

    check_episode_counts(episodes, workers)  # before the first condition, not after it
    unknown = [c for c in conditions if c not in CONDITIONS]
    if unknown:
        raise ValueError(f"unknown condition(s) {', '.join(unknown)}; valid: {', '.join(CONDITIONS)}")
    if not conditions:
        raise ValueError("no condition given")
    twice = sorted({c for c in conditions if conditions.count(c) > 1})
    if twice:
        raise ValueError(f"condition(s) {', '.join(twice)} given twice")
    probe = load(policy)
    built: set[str] = set()
    planned: dict[str, dict] = {}
    for name in conditions:  # every condition, before the first runs
        try:
            task, resolved, perturb = check_point(probe, env, dict(env_options), CONDITIONS[name], built)
        except (TypeError, ValueError) as error:
            raise ValueError(f"condition {name}: {error}") from None
        planned[name] = evaluation_settings(policy, task, resolved, perturb, seed, episodes)
    stored: dict[str, dict] = {}
    if out is not None:
        task, resolved = planned[conditions[0]]["env"], planned[conditions[0]]["env_options"]
        for name, perturb in CONDITIONS.items():  # the folder's other conditions too: one run's settings
            expected = planned.get(name) or evaluation_settings(
                policy, task, resolved, Perturbations.parse(perturb).as_dict(), seed, episodes)
            if (found := reusable(out / f"{name}.json", expected)) is not None:
                stored[name] = found
    results: dict[str, dict] = {}
    for name in conditions:
        result, how = stored.get(name), "reused"
        if result is None:
            result = evaluate(policy, env, dict(env_options), episodes, seed, workers, perturbations=CONDITIONS[name])
            result.pop("trace", None)
            how = f"{result['wall_seconds']:.0f} s"
            if out is not None:
                atomic_write_json(out / f"{name}.json", result, make_parents=True)
        results[name] = result
        log(f"{name:<22} {result['successes']}/{result['episodes']} ({how})")
    for name in CONDITIONS:
        if name in stored and name not in results:
            results[name] = stored[name]
            log(f"{name:<22} {stored[name]['successes']}/{stored[name]['episodes']} (kept from an earlier run)")
    return results


def main(argv: list[str] | None = None) -> int:
    from rs_panda_grasp.files import output_folder
    from rs_panda_grasp.policies import HELD_OUT_SEED, add_rollout_arguments, parse_env_options

    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.stress", description=__doc__.splitlines()[0])
    parser.add_argument("policy", help="checkpoint path, exported .onnx/.pt, or a built-in policy (as evaluate)")
    add_rollout_arguments(parser, episodes=200, seed=HELD_OUT_SEED, json_output=False)
    parser.add_argument("--workers", type=int, help="processes (default: min(2, cores))")
    parser.add_argument("--conditions", nargs="+", default=list(CONDITIONS), metavar="NAME",
                        help=f"which conditions (default all): {', '.join(CONDITIONS)}")
    parser.add_argument("--out", type=output_folder, help="write each condition's evaluation JSON and stress.md here; a rerun with the same "
                             "settings reuses them, one with other settings is refused")
    args = parser.parse_args(argv)
    try:
        results = stress(args.policy, args.env, parse_env_options(args.env_option), args.episodes, args.seed, args.workers,
                         args.conditions, args.out)
    except (FileNotFoundError, ValueError, TypeError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    first = next(iter(results.values()))
    options = " ".join(f"{k}={v}" for k, v in first["env_options"].items() if k != "reward")
    text = (f"{args.policy} on {first['env']} {options}; {args.episodes} episodes per row, seeds {args.seed}-"
            f"{args.seed + args.episodes - 1}, the same in every row\n\n{table(results)}\n")
    print("\n" + text)
    if args.out is not None:
        from rs_panda_grasp.files import atomic_write_text

        atomic_write_text(args.out / "stress.md", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
