"""Run a policy in simulation the way a real Panda would, and check its commands against Franka's limits.

    python -m rs_panda_grasp.deploy_check POLICY [--env NAME] [--env-option key=value ...] [--stop-seconds 0.5]
        [--episodes 20] [--seed 424242] [--rate-limit] [--perturb key=value ...] [--json out.json]

POLICY is an exported file (``.onnx``/``.pt`` from :mod:`rs_panda_grasp.export`), a checkpoint, or
``scripted``. The policy acts at 250 Hz as in training; its joint-velocity references are
re-sampled to the robot's 1 kHz by linear interpolation (the paper's Section 5.4) and the
joint-velocity controller runs at every 1 ms physics step (``physics_timestep=0.001``). For every
1 kHz reference the check computes the commanded velocity, acceleration (first difference / 1 ms)
and jerk (second difference / 1 ms^2) per joint, and reports their maxima against libfranka's
joint-velocity limits, the share of ticks that violate any, and the task's success.

Those references are what the policy outputs, but in training they drive the paper's soft torque
law, which joints 6-7 (kv 0.5, 0.1) follow only loosely; Franka's velocity interface tracks them
tightly. So the check also reports the law as the torque interface would take it (libfranka's
``Torques`` exclude gravity and friction): ``M(q) kv (qdot_ref - qdot) + c(q, qdot)`` per tick, its
magnitude and rate against Franka's torque limits (:class:`TorqueMonitor`), and the joint angles
against Franka's position limits (:class:`PositionMonitor`).

A real motion must end at a zero command: after each episode the check commands zero for
``--stop-seconds`` (through the limiter, if asked), continuing the episode's stream, and reports the
stop's violations, when the command came to rest, each joint's travel and whether the object stayed
held. Exit status 1 when any limit is violated or a stop does not come to rest (0 when all hold; 2
for bad input).

``--rate-limit`` passes every 1 kHz reference through :class:`RateLimiter`, a limiter in the spirit
of libfranka's ``limitRate``: the acceleration bounded so the jerk limit can still brake before the
velocity limit, then the jerk, then the velocity clipped, given the last command; it reports the
success the policy keeps under it.
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

import numpy as np

from rs_panda_grasp.deploy_limits import (  # noqa: F401 - re-exported: the check's instruments and limits
    FRANKA_CONTROL_PERIOD,
    FRANKA_MAX_JOINT_ACCELERATION,
    FRANKA_MAX_JOINT_JERK,
    FRANKA_MAX_JOINT_TORQUE,
    FRANKA_MAX_JOINT_VELOCITY,
    FRANKA_MAX_TORQUE_RATE,
    CommandMonitor,
    Limits,
    PositionMonitor,
    RateLimiter,
    TorqueMonitor,
    franka_torque,
)

USAGE_EXIT = 2
#: Task options the check sets itself: the physics runs at the robot's 1 kHz, the policy at the rate it trained at.
RATES_FIXED_HERE = ("physics_timestep", "control_freq")
#: Zero commands after each episode, s: braking from Franka's top speed at its lowest acceleration limit
#: (2.175 rad/s at 7.5 rad/s^2, joint 2) takes 0.29 s plus the jerk ramps; 0.5 s leaves room.
STOP_SECONDS = 0.5
#: A command this small (rad/s) is zero: libfranka's motion may finish.
COMMAND_AT_REST = 1e-9


class _Stream:
    """Which monitors the 1 kHz stream feeds: the episode's, then (after it) its stop's."""

    def __init__(self, limiter: RateLimiter | None) -> None:
        self.limiter = limiter
        self.episode_commands, self.episode_torques = CommandMonitor(), TorqueMonitor()
        self.stop_commands, self.stop_torques = CommandMonitor(), TorqueMonitor()
        self.positions = PositionMonitor()
        self.commands, self.torques = self.episode_commands, self.episode_torques
        self.stop_ticks = self.last_moving_tick = 0

    def start_episode(self) -> None:
        self.episode_commands.reset()
        self.episode_torques.reset()
        if self.limiter is not None:
            self.limiter.reset()
        self.commands, self.torques = self.episode_commands, self.episode_torques

    def start_stop(self) -> None:
        self.stop_commands.continue_from(self.episode_commands)
        self.stop_torques.continue_from(self.episode_torques)
        self.commands, self.torques = self.stop_commands, self.stop_torques
        self.stop_ticks = self.last_moving_tick = 0

    def __call__(self, reference: np.ndarray) -> np.ndarray:
        command = self.commands(self.limiter(reference) if self.limiter is not None else reference)
        if self.commands is self.stop_commands:
            self.stop_ticks += 1
            if np.abs(command).max() > COMMAND_AT_REST:
                self.last_moving_tick = self.stop_ticks
        return command


def _stop(task: Any, stream: _Stream, seconds: float) -> dict[str, Any]:
    """After the episode, command zero velocity for ``seconds`` (through the limiter, if any), as a cell would to finish.

    Returns when the command came to rest (ms; None if it had not), how far each joint travelled
    meanwhile, and whether the object was held before and after.
    """
    model, data, law = task._mj_model, task._mj_data, task._law
    held_before = bool(task._check_success())
    q_start = data.qpos[task._arm_qpos].copy()
    stream.start_stop()
    zero = np.zeros(law.max_joint_velocity.shape)
    for _ in range(math.ceil(round(seconds / task.control_timestep, 9))):
        law.set_goal(zero)
        law.step_physics(model, data)  # the numpy path: the hook and the recorder see every tick
    at_rest = stream.last_moving_tick < stream.stop_ticks
    return {
        "command_at_rest_ms": (stream.last_moving_tick + 1) * FRANKA_CONTROL_PERIOD * 1e3 if at_rest else None,  # its first zero
        "joint_travel": np.abs(data.qpos[task._arm_qpos] - q_start).tolist(),
        "joint_speed_after": np.abs(data.qvel[task._arm_dof]).tolist(),  # the law's soft joints coast on
        "held_before": held_before,
        "held_after": bool(task._check_success()),
    }


def _stop_report(stops: list[dict[str, Any]], stream: _Stream, seconds: float) -> dict[str, Any]:
    commands, torques = stream.stop_commands.report(), stream.stop_torques.report()
    rest = [s["command_at_rest_ms"] for s in stops]
    within = commands["velocity_ok"] and commands["acceleration_ok"] and commands["jerk_ok"]
    return {
        "seconds": seconds,
        "episodes_at_rest": sum(r is not None for r in rest),
        "max_command_at_rest_ms": max((r for r in rest if r is not None), default=None),
        "max_joint_travel": np.max([s["joint_travel"] for s in stops], axis=0).tolist(),
        "max_joint_speed_after": np.max([s["joint_speed_after"] for s in stops], axis=0).tolist(),  # rad/s, the simulated arm at the end
        "held_before": sum(s["held_before"] for s in stops),
        "held_after": sum(s["held_before"] and s["held_after"] for s in stops),
        "commands": commands,
        "torque_interface": torques,
        "within_limits": bool(within and torques["within_limits"] and all(r is not None for r in rest)),
    }


def check(
    policy_spec: str,
    env_name: str | None = None,
    env_options: dict | None = None,
    episodes: int = 20,
    seed: int = 424242,  # policies.HELD_OUT_SEED, written out to keep this module's import light (tested equal)
    rate_limit: bool = False,
    perturbations: dict | None = None,
    stop_seconds: float = STOP_SECONDS,
) -> dict[str, Any]:
    """Run ``episodes`` episodes at 1 kHz physics, each then stopped; success and the command statistics.

    ``perturbations``: a real cell's departures by name, as ``evaluate --perturb`` takes them
    (:mod:`rs_panda_grasp.perturbations`: latency, sensing errors, mass, friction).
    ``stop_seconds``: zero commands after each episode (0: no stop phase).
    """
    import torch

    import rs_panda_grasp  # noqa: F401
    from rs_panda_grasp.gym_env import make_task, split_options
    from rs_panda_grasp.perturbations import Perturbations
    from rs_panda_grasp.policies import check_episode_counts, load
    from rs_panda_grasp.rollout import run_episode

    torch.set_num_threads(1)
    check_episode_counts(episodes)
    if not (isinstance(stop_seconds, (int, float)) and math.isfinite(stop_seconds) and stop_seconds >= 0):
        raise ValueError(f"stop_seconds must be a finite number >= 0 (0: no stop phase), got {stop_seconds!r}")
    perturb = Perturbations.parse(perturbations)
    policy = load(policy_spec)
    options = dict(getattr(policy, "env_options", {}) if env_name is None else {})
    options.update(env_options or {})
    for fixed in RATES_FIXED_HERE:
        if fixed in (env_options or {}):
            raise ValueError(f"env option {fixed!r} is fixed by the check (1 kHz physics, the policy at its trained rate); leave it out")
    options, _ = split_options(options)  # the task's own starts (a training warm start is a front-end option)
    options["physics_timestep"] = FRANKA_CONTROL_PERIOD
    env_name = env_name or getattr(policy, "env_name", None) or "PandaGraspCube"
    perturb.check_hard_reset(bool(options.get("hard_reset", False)))
    env = make_task(env_name, options)
    perturb.apply_dynamics(env)
    stream = _Stream(RateLimiter() if rate_limit else None)
    law = env._law
    scratch = np.zeros(env.sim.model._model.nv)

    def recording(compute: Any, task: Any) -> Any:
        model, arm_qpos = task.sim.model._model, task._arm_qpos

        def compute_and_record(data: Any, qdot_ref: np.ndarray) -> np.ndarray:
            stream.torques(franka_torque(model, data, law, qdot_ref, scratch))
            stream.positions(data.qpos[arm_qpos])
            return compute(data, qdot_ref)
        return compute_and_record

    results, stops = [], []
    try:
        def on_start(task) -> None:
            nonlocal law
            law = task._law  # rebuilt at every reset
            law.reference_hook = stream
            law.compute = recording(law.compute, task)  # the numpy path's per-tick torques and angles
            stream.start_episode()

        for i in range(episodes):
            results.append(run_episode(env, perturb.wrap(policy, seed + i), seed + i, on_start=on_start).success)
            if stop_seconds > 0:
                stops.append(_stop(env, stream, stop_seconds))
    finally:
        law.reference_hook = None
        env.close()
    commands, torque_interface, positions = stream.episode_commands.report(), stream.episode_torques.report(), stream.positions.report()
    within_limits = commands["velocity_ok"] and commands["acceleration_ok"] and commands["jerk_ok"]
    stop = _stop_report(stops, stream, stop_seconds) if stops else None
    return {
        "policy": policy_spec,
        "env": env_name,
        "env_options": {k: v for k, v in options.items() if k != "reward"},
        "episodes": episodes,
        "seed": seed,
        "rate_limit": rate_limit,
        "perturbations": perturb.as_dict(),
        "policy_rate_hz": float(env.control_freq),
        "successes": int(sum(results)),
        "success_rate": sum(results) / episodes,
        "commands": commands,  # the episodes' stream; the stop's is under "stop"
        "within_limits": within_limits,
        "torque_interface": torque_interface,
        "position_limits": positions,
        "stop": stop,
        "passes": bool(within_limits and torque_interface["within_limits"] and positions["within_limits"]
                       and (stop is None or stop["within_limits"])),
    }


def format_result(result: dict[str, Any]) -> str:
    c = result["commands"]
    lines = [
        f"{result['policy']} on {result['env']} at 1 kHz physics, references re-sampled {result['policy_rate_hz']:g} -> 1000 Hz"
        + (", rate-limited" if result["rate_limit"] else "")
        + "".join(f", {k}={v}" for k, v in result.get("perturbations", {}).items()),
        f"  success        {result['successes']}/{result['episodes']} (seeds {result['seed']}..{result['seed'] + result['episodes'] - 1})",
        f"  {'joint':<12}" + "".join(f"{j:>10}" for j in range(1, 8)),
    ]
    for name, key, limit in (("|v| rad/s", "max_velocity", "velocity_limit"), ("|a| rad/s^2", "max_acceleration", "acceleration_limit"),
                             ("|j| rad/s^3", "max_jerk", "jerk_limit")):
        lines.append(f"  {name:<12}" + "".join(f"{v:10.4g}" for v in c[key]))
        lines.append(f"  {'  limit':<12}" + "".join(f"{v:10.4g}" for v in c[limit]))
    lines.append(
        f"  ticks violating a limit: {c['violating_ticks']:,} of {c['ticks']:,} ({100 * c['violating_share']:.1f}%) -> "
        + ("within Franka's limits" if result["within_limits"] else "VIOLATES Franka's limits")
    )
    t = result["torque_interface"]
    lines.append("  the law on the torque interface, tau_d = M(q) kv (qdot_ref - qdot) + c(q, qdot) (this model's M):")
    for name, key, limit in (("|tau| N m", "max_torque", "torque_limit"), ("|dtau| N m/s", "max_torque_rate", "torque_rate_limit")):
        limits = t[limit] if isinstance(t[limit], list) else [t[limit]] * 7
        lines.append(f"  {name:<12}" + "".join(f"{v:10.4g}" for v in t[key]))
        lines.append(f"  {'  limit':<12}" + "".join(f"{v:10.4g}" for v in limits))
    lines.append(
        f"  ticks violating a limit: {t['violating_ticks']:,} of {t['ticks']:,} ({100 * t['violating_share']:.1f}%) -> "
        + ("within Franka's limits" if t["within_limits"] else "VIOLATES Franka's limits")
    )
    p = result.get("position_limits")
    if p is not None:
        lines.append(f"  {'q margin rad':<12}" + "".join(f"{v:10.4g}" for v in p["min_margin"])
                     + "   (closest approach to a position limit)")
        lines.append(f"  ticks past a position limit: {p['violating_ticks']:,} of {p['ticks']:,} -> "
                     + ("within Franka's limits" if p["within_limits"] else "VIOLATES Franka's limits (the robot's reflex stops it)"))
    stop = result.get("stop")
    if stop is not None:
        rest = stop["max_command_at_rest_ms"]
        lines.append(f"  stop: {stop['seconds']:g} s of zero commands after each episode: the command at rest in "
                     f"{stop['episodes_at_rest']}/{result['episodes']} episodes" + (f", after at most {rest:g} ms" if rest is not None else ""))
        lines.append(f"  {'travel rad':<12}" + "".join(f"{v:10.4g}" for v in stop["max_joint_travel"]) + "   (while stopping)")
        lines.append(f"  {'|v| at end':<12}" + "".join(f"{v:10.4g}" for v in stop["max_joint_speed_after"])
                     + "   (the simulated joints when the stop ends: the law's soft gains let them coast)")
        sc, st = stop["commands"], stop["torque_interface"]
        lines.append(f"  {'|a| rad/s^2':<12}" + "".join(f"{v:10.4g}" for v in sc["max_acceleration"]))
        lines.append(f"  ticks violating a limit while stopping: velocity interface {sc['violating_ticks']:,}, torque interface "
                     f"{st['violating_ticks']:,}, of {sc['ticks']:,} -> " + ("within Franka's limits" if stop["within_limits"] else "VIOLATES Franka's limits"))
        lines.append(f"  object held after the stop: {stop['held_after']} of the {stop['held_before']} episodes that ended holding it")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    from rs_panda_grasp.files import atomic_write_json
    from rs_panda_grasp.policies import HELD_OUT_SEED, add_rollout_arguments, parse_env_options

    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.deploy_check", description="Check a policy's commands against Franka's limits at 1 kHz.")
    parser.add_argument("policy", help="exported .onnx/.pt, a checkpoint, or scripted")
    add_rollout_arguments(parser, episodes=20, seed=HELD_OUT_SEED)
    parser.add_argument("--rate-limit", action="store_true", help="apply a libfranka-style rate limiter to the 1 kHz references")
    parser.add_argument("--perturb", action="append", metavar="KEY=VALUE",
                        help="a departure from the training cell, repeatable, as evaluate takes it (e.g. action_delay=5: 20 ms of latency)")
    parser.add_argument("--stop-seconds", type=float, default=STOP_SECONDS,
                        help=f"zero commands after each episode, checked as the episode is (default {STOP_SECONDS:g}; 0: no stop phase)")
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    args = parser.parse_args(argv)
    try:
        result = check(args.policy, args.env, parse_env_options(args.env_option), args.episodes, args.seed, args.rate_limit,
                       parse_env_options(args.perturb, what="perturbation"), args.stop_seconds)
    except (FileNotFoundError, ValueError, TypeError) as error:
        print(f"error: {error}", file=sys.stderr)
        return USAGE_EXIT
    print(format_result(result))
    if args.json:
        try:
            atomic_write_json(args.json, result, make_parents=True)
        except OSError as error:  # os.access lets root through where the write then fails (/proc, /sys)
            print(f"error: {args.json}: {error.strerror or error}", file=sys.stderr)
            return USAGE_EXIT
    return 0 if result["passes"] else 1


if __name__ == "__main__":
    sys.exit(main())
