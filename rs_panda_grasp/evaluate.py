"""Evaluate a policy the way the paper reports it, episodes spread over processes.

    python -m rs_panda_grasp.evaluate CHECKPOINT [--env NAME] [--env-option key=value ...]
        [--episodes 100] [--seed 424242] [--workers 2] [--json out.json] [--trace trace.npz] [--perturb key=value ...]

CHECKPOINT is a training checkpoint (stage dir, ``final/``, ``step_N/`` or model.zip) or one of ``scripted``,
``random``, ``zero``, ``limit_exit`` (the joint-limit floor the starts set). The deterministic policy runs with its
saved normalisation. Reported (and written as JSON, with the environment it ran in: rs_panda_grasp/provenance.py):

* success rate (an episode succeeds if any step is grasped and lifted) with a 95% Wilson interval;
* mean episode return and mean steps with success;
* % of steps with any joint inside the 15% joint-limit band (paper Fig. 7), split into the steps
  the start forces (:func:`band_steps`: a joint that began inside its band and has not left it yet)
  and the steps the policy causes (a joint back inside its band after having been out of it);
* mean |qddot| over arm joints and steps, and torque smoothness: mean |tau_t - tau_{t-1}|
  of the commanded arm torques between policy steps, N m (Figs. 8-9); steps with an obstacle collision, episodes with any;
* time to first lift: seconds from the start to the first successful step (successful episodes);
* how each failed episode failed (:func:`failure_kind`): never grasped, grasped but not lifted, or lifted
  without both finger pads on the object (a tilted grasp held by a finger's body; success counts the pads);
* on a mixed scene (``PandaGraspAnyObject``), each episode's object and the results per object (``per_object``).

``--perturb`` adds what a real cell departs from the training one by (command latency, object-position
and velocity sensing errors, object mass, grasp friction; :mod:`rs_panda_grasp.perturbations`).

Episode ``i`` uses seed ``seed + i`` whatever the number of workers, so results reproduce.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from typing import Any

import numpy as np

from rs_panda_grasp import rollout
from rs_panda_grasp.evaluate_format import format_result
from rs_panda_grasp.policies import HELD_OUT_SEED
from rs_panda_grasp.processes import quiet_forkserver
from rs_panda_grasp.rewards import inside_band
from rs_panda_grasp.tasks.state import ARM_DOF, STATE_LAYOUT

_JOINT_VEL = STATE_LAYOUT["joint_vel"]


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95% Wilson score interval for a binomial proportion (sound at 0/n and n/n)."""
    if n == 0:
        return (0.0, 1.0)
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


#: Initial states that agree to this many decimals (metres, radians) count as the same start.
START_DECIMALS = 9


def start_fingerprint(env) -> str:
    """A short digest of the episode's initial MuJoCo state (qpos, qvel): equal digests, same start."""
    import hashlib

    d = env._mj_data
    state = np.concatenate([d.qpos, d.qvel]).round(START_DECIMALS) + 0.0  # + 0.0 folds -0.0 into 0.0
    return hashlib.sha1(state.tobytes()).hexdigest()[:12]


def distinct_episodes(episodes: list[dict]) -> list[dict]:
    """One episode per distinct (start, return): identical episodes are one trial, not many.

    A deterministic policy on an env without randomness runs the same episode every time; counting
    it n times would give a confidence interval that the data cannot support.
    """
    seen: dict[tuple[str, float], dict] = {}
    for e in episodes:
        seen.setdefault((e.get("start", f"seed {e.get('seed')}"), round(e["return"], 6)), e)
    return list(seen.values())


#: The kinds :func:`failure_kind` tells apart, in the order the summary lists them.
FAILURE_KINDS = ("never_grasped", "grasped_not_lifted", "lifted_without_both_pads")


def failure_kind(success: bool, ever_grasped: bool, max_object_height: float, lift_height: float) -> str | None:
    """Why an episode failed (None if it succeeded): what a user reads first when a success rate falls short."""
    if success:
        return None
    if max_object_height > lift_height:
        return "lifted_without_both_pads"
    return "grasped_not_lifted" if ever_grasped else "never_grasped"


class BandSteps:
    """Counts an episode's steps with a joint in its limit band, and which of them the policy caused.

    With 2% joint noise the elbow starts inside its band in about half the episodes, and the paper's
    gains need ~15 steps to drive it out at full speed (``limit_exit``): those steps are the start's.
    A step is a *re-entry* when some joint is inside its band after having been outside it earlier
    in the episode (its start included): no start forces that, the policy does. Every band step is
    one or the other, so ``band = start + re-entry``.
    """

    def __init__(self, inside_at_start: np.ndarray) -> None:
        self.has_been_out = ~np.asarray(inside_at_start, dtype=bool)
        self.band = 0
        self.reentry = 0

    def add(self, inside: np.ndarray) -> None:
        """One step's per-joint band flags (the info's ``joints_near_limit``)."""
        if inside.any():
            self.band += 1
            if (inside & self.has_been_out).any():
                self.reentry += 1
        self.has_been_out |= ~inside


def band_steps(env) -> BandSteps:
    """A :class:`BandSteps` for ``env``'s episode, from its start (call it right after the reset)."""
    return BandSteps(inside_band(env._arm_qpos_view, env._joint_low, env._joint_high, env._joint_band))


def run_episode(env, policy, seed: int, trace: bool = False, warm_start=None) -> dict[str, Any]:
    """One evaluation episode (:func:`rs_panda_grasp.rollout.run_episode`); returns its metrics (and traces if asked).

    ``warm_start`` (a :class:`~rs_panda_grasp.gym_env.ScriptedWarmStart`) only when asked for explicitly.
    """
    start, family, factors = [], [], []  # family: the object a mixed scene drew (None on a one-object task)
    band: list[BandSteps] = []
    per_joint = np.zeros(ARM_DOF)
    sums = {"qacc": 0.0, "dtau": 0.0, "collision": 0, "grasped": False, "max_height": -math.inf}
    prev_tau: list[np.ndarray] = []
    qvel_trace, tau_trace = [], []

    def on_start(task) -> None:
        if warm_start is not None:
            warm_start(task)
        start.append(start_fingerprint(task))
        family.append(getattr(task, "active_family", None))
        factors.append(drawn_factors(task))
        band.append(band_steps(task))

    def on_step(step) -> None:
        info = step.info
        tau = env._mj_data.ctrl[env._arm_act].copy()
        if prev_tau:
            sums["dtau"] += float(np.mean(np.abs(tau - prev_tau[0])))
        prev_tau[:] = [tau]
        sums["qacc"] += info["mean_abs_qacc"]
        band[0].add(info["joints_near_limit"])
        per_joint[:] += info["joints_near_limit"]
        sums["collision"] += int(info["collision"])
        sums["grasped"] = sums["grasped"] or info["grasped"]
        sums["max_height"] = max(sums["max_height"], info["object_height"])
        if trace:
            qvel_trace.append(step.obs[_JOINT_VEL].copy())
            tau_trace.append(tau)

    episode = rollout.run_episode(env, policy, seed, on_start=on_start, on_step=on_step)
    steps = episode.steps
    first = episode.first_success
    out: dict[str, Any] = {
        "seed": seed,
        "start": start[0],
        "success": episode.success,
        "return": episode.ret,
        "steps": steps,
        "success_steps": episode.success_steps,
        "near_limit_fraction": band[0].band / steps,
        "band_reentry_fraction": band[0].reentry / steps,
        "near_limit_fraction_per_joint": (per_joint / steps).tolist(),
        "mean_abs_qacc": sums["qacc"] / steps,
        "torque_smoothness": sums["dtau"] / max(1, steps - 1),
        "collision_steps": sums["collision"],
        "time_to_first_lift": None if first is None else (first + 1) * env.control_timestep,
        "failure": failure_kind(episode.success, sums["grasped"], sums["max_height"], env.lift_height),
    }
    if family[0] is not None:
        out["object"] = family[0]
    out.update(factors[0])
    if trace:
        out["trace"] = {"joint_velocity": np.array(qvel_trace), "torque": np.array(tau_trace)}
    return out


def _worker(job: tuple[str, str, dict, list[int], bool, dict]) -> list[dict]:
    policy_spec, env_name, env_options, seeds, trace_first, perturb_options = job
    import torch

    torch.set_num_threads(1)
    import rs_panda_grasp  # noqa: F401
    from rs_panda_grasp.gym_env import make_task, split_options
    from rs_panda_grasp.perturbations import Perturbations
    from rs_panda_grasp.policies import load
    from rs_panda_grasp.threads import single_blas_thread

    policy = load(policy_spec)
    perturbations = Perturbations.parse(perturb_options)
    _, warm = split_options(env_options)
    env = make_task(env_name, env_options)
    perturbations.apply_dynamics(env)
    warm_start = warm if warm.probability > 0.0 else None
    with single_blas_thread():  # a teacher's (or scripted start's) numbers do not depend on the machine
        results = [run_episode(env, perturbations.wrap(policy, s), s, trace=(trace_first and i == 0), warm_start=warm_start)
                   for i, s in enumerate(seeds)]
    env.close()
    return results


def summarise(episodes: list[dict]) -> dict[str, Any]:
    """Aggregate per-episode metrics into the report's numbers."""
    n = len(episodes)
    wins = sum(e["success"] for e in episodes)
    trials = distinct_episodes(episodes)
    trial_wins = sum(e["success"] for e in trials)
    lo, hi = wilson_interval(trial_wins, len(trials))
    lifts = [e["time_to_first_lift"] for e in episodes if e["time_to_first_lift"] is not None]
    returns = np.array([e["return"] for e in episodes])
    out = {
        "episodes": n,
        "successes": wins,
        "success_rate": wins / n if n else 0.0,
        "distinct_starts": len({e.get("start", f"seed {e.get('seed')}") for e in episodes}),
        "distinct_episodes": len(trials),
        "distinct_successes": trial_wins,
        "success_rate_ci95": [lo, hi],  # over distinct episodes: the trials the data holds
        "mean_return": float(returns.mean()) if n else 0.0,
        "std_return": float(returns.std()) if n else 0.0,
        "mean_success_steps": float(np.mean([e["success_steps"] for e in episodes])) if n else 0.0,
        "joint_limit_step_percent": 100.0 * float(np.mean([e["near_limit_fraction"] for e in episodes])) if n else 0.0,
        "joint_limit_step_percent_per_joint": (
            (100.0 * np.mean([e["near_limit_fraction_per_joint"] for e in episodes], axis=0)).tolist() if n else [0.0] * ARM_DOF
        ),
        "mean_abs_qacc": float(np.mean([e["mean_abs_qacc"] for e in episodes])) if n else 0.0,
        "torque_smoothness": float(np.mean([e["torque_smoothness"] for e in episodes])) if n else 0.0,
        "collision_steps": int(sum(e["collision_steps"] for e in episodes)),
        "episodes_with_collision": int(sum(e["collision_steps"] > 0 for e in episodes)),
        "time_to_first_lift_mean_s": float(np.mean(lifts)) if lifts else None,
        "failures": {kind: sum(e.get("failure") == kind for e in episodes) for kind in FAILURE_KINDS},
    }
    if n and all("band_reentry_fraction" in e for e in episodes):  # episodes recorded before the split lack it
        # the band's steps caused by a joint coming back into it (BandSteps); the starts force the rest
        out["joint_limit_reentry_step_percent"] = 100.0 * float(np.mean([e["band_reentry_fraction"] for e in episodes]))
        out["episodes_reentering_band"] = int(sum(e["band_reentry_fraction"] > 0 for e in episodes))
    if n and all("object" in e for e in episodes):  # a mixed scene: which objects the misses are on
        out["per_object"] = per_object(episodes)
    for key, (table, edges) in FACTOR_TABLES.items():  # drawn per episode: success against the factor
        if n and all(key in e for e in episodes):
            out[table] = per_factor(episodes, key, edges)
    return out


#: Per-episode dynamics factor -> (the summary's table of it, the bin edges it groups episodes by).
#: Friction: a tenth to a fifth of the model's (the stress test's tenth), a fifth to a half, a half and up.
#: Mass: lighter than the model's, up to twice, twice and up (thirds of a log-uniform 0.5-4 draw).
FACTOR_TABLES = {"grasp_friction_scale": ("per_friction", (0.2, 0.5)), "object_mass_scale": ("per_mass", (1.0, 2.0))}


def drawn_factors(task) -> dict[str, float]:
    """The dynamics factors the task drew for this episode (only those its options randomise)."""
    out = {}
    if task.grasp_friction_range is not None:
        out["grasp_friction_scale"] = task.grasp_friction.scale
    if task.object_mass_range is not None:
        out["object_mass_scale"] = task.object_mass.scale
    return out


def per_factor(episodes: list[dict], key: str, edges: tuple[float, float]) -> dict[str, dict[str, int]]:
    """Episodes and successes by the episode's factor ``key``, in three bins split at ``edges``."""
    lo, hi = edges
    names = (f"<{lo:g}", f"{lo:g}-{hi:g}", f">={hi:g}")
    table = {name: {"episodes": 0, "successes": 0} for name in names}
    for e in episodes:
        scale = e[key]
        row = table[names[0] if scale < lo else names[1] if scale < hi else names[2]]
        row["episodes"] += 1
        row["successes"] += int(e["success"])
    return {name: row for name, row in table.items() if row["episodes"]}


def per_object(episodes: list[dict]) -> dict[str, dict[str, Any]]:
    """Episodes, successes and failure kinds for each object a mixed scene drew, in name order."""
    table: dict[str, dict[str, Any]] = {}
    for e in sorted(episodes, key=lambda e: e["object"]):
        row = table.setdefault(e["object"], {"episodes": 0, "successes": 0, "failures": dict.fromkeys(FAILURE_KINDS, 0)})
        row["episodes"] += 1
        row["successes"] += int(e["success"])
        if e.get("failure"):
            row["failures"][e["failure"]] += 1
    return table


def episode_task(policy: Any, env_name: str | None, env_options: dict | None) -> tuple[str, dict[str, Any]]:
    """The task and options the episodes run: the policy's own without ``env_name`` (its training warm
    start left out), ``env_options`` over them, and ``scripted_start`` recorded (the warm start they ran)."""
    from rs_panda_grasp.gym_env import split_options

    options = split_options(getattr(policy, "env_options", {}))[0] if env_name is None else {}
    options.update(env_options or {})
    options["scripted_start"] = split_options(options)[1].probability
    return env_name or getattr(policy, "env_name", None) or "PandaGraspCube", options


def evaluate(
    policy_spec: str,
    env_name: str | None = None,
    env_options: dict | None = None,
    episodes: int = 100,
    seed: int = HELD_OUT_SEED,
    workers: int | None = None,
    trace: bool = False,
    perturbations: dict | None = None,
) -> dict[str, Any]:
    """Evaluate ``policy_spec`` on ``env_name`` (default: the checkpoint's env) over ``episodes`` seeds.

    ``perturbations``: :class:`~rs_panda_grasp.perturbations.Perturbations` by name (latency, sensing
    errors, object mass, grasp friction); checked here, before any worker starts.
    """
    from rs_panda_grasp.gym_env import task_class
    from rs_panda_grasp.perturbations import Perturbations
    from rs_panda_grasp.policies import check_episode_counts, load, policy_notes

    check_episode_counts(episodes, workers)
    perturb = Perturbations.parse(perturbations)
    probe = load(policy_spec)  # fail early on a missing or mismatched checkpoint
    env_name, options = episode_task(probe, env_name, env_options)
    task_class(env_name)  # an unknown env fails here, before any worker starts
    workers = max(1, min(workers or min(2, os.cpu_count() or 1), episodes))
    seeds = [seed + i for i in range(episodes)]
    chunks = [seeds[i::workers] for i in range(workers)]
    perturb.check_hard_reset(bool(options.get("hard_reset", False)))  # before any worker starts
    jobs = [(policy_spec, env_name, options, chunk, trace and k == 0, perturb.as_dict()) for k, chunk in enumerate(chunks)]
    t0 = time.perf_counter()
    if workers == 1:
        parts = [_worker(jobs[0])]
    else:
        with quiet_forkserver().Pool(workers) as pool:  # Ctrl-C: the parent terminates it
            parts = pool.map(_worker, jobs)
    elapsed = time.perf_counter() - t0
    per_episode = sorted((e for part in parts for e in part), key=lambda e: e["seed"])
    traces = [e.pop("trace") for e in per_episode if "trace" in e]
    result = {
        "checkpoint": policy_spec,
        "env": env_name,
        "env_options": options,
        "perturbations": perturb.as_dict(),
        "seed": seed,
        "workers": workers,
        "wall_seconds": elapsed,
        **summarise(per_episode),
        "per_episode": per_episode,
    }
    result.update(policy_notes(probe))  # an unfinished stage's weights, a policy blind to the object's orientation
    if traces:
        result["trace"] = traces[0]
    return result


def main(argv: list[str] | None = None) -> int:
    from rs_panda_grasp.files import atomic_write_json, atomic_write_npz, result_file
    from rs_panda_grasp.provenance import software_environment
    from rs_panda_grasp.policies import add_rollout_arguments, parse_env_options

    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.evaluate", description="Evaluate a policy.")
    parser.add_argument("checkpoint", help="checkpoint path, exported .onnx/.pt, or scripted / teacher[:key=value,...] / random / zero / limit_exit")
    add_rollout_arguments(parser, episodes=100, seed=HELD_OUT_SEED)
    parser.add_argument("--workers", type=int, help="processes (default: min(2, cores))")
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    parser.add_argument("--trace", type=result_file(".npz"), help="also save joint velocities and torques of the first episode (a .npz file)")
    parser.add_argument("--perturb", action="append", metavar="KEY=VALUE",
                        help="a departure from the training cell, repeatable (rs_panda_grasp/perturbations.py): action_delay, "
                             "object_position_noise, object_position_bias, joint_velocity_noise, object_mass_scale, grasp_friction_scale")
    args = parser.parse_args(argv)
    try:
        result = evaluate(args.checkpoint, args.env, parse_env_options(args.env_option), args.episodes, args.seed, args.workers,
                          trace=bool(args.trace), perturbations=parse_env_options(args.perturb, what="perturbation"))
    except (FileNotFoundError, ValueError, TypeError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    trace = result.pop("trace", None)
    print(format_result(result))
    try:
        if args.json:
            atomic_write_json(args.json, {**result, "environment": software_environment()}, make_parents=True)
        if args.trace and trace is not None:
            atomic_write_npz(args.trace, trace)
    except OSError as error:  # checked up front; a disk filled or a folder removed meanwhile still ends in one line
        return print(f"error: {error.filename or ''}: {error.strerror or error}", file=sys.stderr) or 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
