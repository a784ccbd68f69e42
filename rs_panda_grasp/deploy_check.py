"""Run a policy in simulation the way a real Panda would, and check its commands against Franka's limits.

    python -m rs_panda_grasp.deploy_check POLICY [--env NAME] [--env-option key=value ...]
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
magnitude and rate against Franka's torque limits (:class:`TorqueMonitor`). Exit status 1 when
either interface's limits are violated (0 when none is; 2 for bad input).

``--rate-limit`` passes every 1 kHz reference through :class:`RateLimiter`, a limiter in the spirit
of libfranka's ``limitRate``: the acceleration bounded so the jerk limit can still brake before the
velocity limit, then the jerk, then the velocity clipped, given the last command; it reports the
success the policy keeps under it.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rs_panda_grasp.franka import (  # noqa: F401 - re-exported: the check's limits
    FRANKA_CONTROL_PERIOD,
    FRANKA_MAX_JOINT_ACCELERATION,
    FRANKA_MAX_JOINT_JERK,
    FRANKA_MAX_JOINT_TORQUE,
    FRANKA_MAX_JOINT_VELOCITY,
    FRANKA_MAX_TORQUE_RATE,
)

USAGE_EXIT = 2
#: Task options the check sets itself: the physics runs at the robot's 1 kHz, the policy at the rate it trained at.
RATES_FIXED_HERE = ("physics_timestep", "control_freq")


@dataclass
class Limits:
    """Per-joint command limits (default: the Panda's, from libfranka)."""

    velocity: np.ndarray = field(default_factory=FRANKA_MAX_JOINT_VELOCITY.copy)
    acceleration: np.ndarray = field(default_factory=FRANKA_MAX_JOINT_ACCELERATION.copy)
    jerk: np.ndarray = field(default_factory=FRANKA_MAX_JOINT_JERK.copy)


class CommandMonitor:
    """Records a stream of 1 kHz velocity commands: per-joint maxima of |v|, |a|, |j| and violating ticks.

    The stream starts from rest (v = a = 0 before the first command), as a robot at standstill.
    """

    def __init__(self, dt: float = FRANKA_CONTROL_PERIOD, limits: Limits | None = None, n: int = 7) -> None:
        self.dt = dt
        self.limits = limits or Limits()
        self.max_velocity = np.zeros(n)
        self.max_acceleration = np.zeros(n)
        self.max_jerk = np.zeros(n)
        self.ticks = 0
        self.violating_ticks = 0
        self.reset()

    def reset(self) -> None:
        """A new episode: the robot at rest."""
        self._v = np.zeros_like(self.max_velocity)
        self._a = np.zeros_like(self.max_velocity)

    def __call__(self, v: np.ndarray) -> np.ndarray:
        a = (v - self._v) / self.dt
        j = (a - self._a) / self.dt
        np.maximum(self.max_velocity, np.abs(v), out=self.max_velocity)
        np.maximum(self.max_acceleration, np.abs(a), out=self.max_acceleration)
        np.maximum(self.max_jerk, np.abs(j), out=self.max_jerk)
        lim = self.limits
        # a hair of tolerance: a limiter that sits exactly on a limit is not violating it
        over = (np.abs(v) > lim.velocity * (1 + 1e-9)) | (np.abs(a) > lim.acceleration * (1 + 1e-9)) | (np.abs(j) > lim.jerk * (1 + 1e-9))
        self.ticks += 1
        self.violating_ticks += int(over.any())
        self._v, self._a = v.copy(), a
        return v

    def report(self) -> dict[str, Any]:
        lim = self.limits
        return {
            "ticks": self.ticks,
            "violating_ticks": self.violating_ticks,
            "violating_share": self.violating_ticks / max(self.ticks, 1),
            "max_velocity": self.max_velocity.tolist(),
            "max_acceleration": self.max_acceleration.tolist(),
            "max_jerk": self.max_jerk.tolist(),
            "velocity_limit": lim.velocity.tolist(),
            "acceleration_limit": lim.acceleration.tolist(),
            "jerk_limit": lim.jerk.tolist(),
            "velocity_ok": bool(np.all(self.max_velocity <= lim.velocity * (1 + 1e-9))),
            "acceleration_ok": bool(np.all(self.max_acceleration <= lim.acceleration * (1 + 1e-9))),
            "jerk_ok": bool(np.all(self.max_jerk <= lim.jerk * (1 + 1e-9))),
        }


class TorqueMonitor:
    """What the paper's law would send on libfranka's torque interface, tick by tick: its maxima and violations.

    libfranka's ``Torques`` exclude gravity and friction (the robot adds them), so the command is the
    law's ``M(q) kv (qdot_ref - qdot) + c(q, qdot)``, computed here from the simulated state (this
    model's M, armature included). It starts from rest (0 before the first tick), as the robot does.
    """

    def __init__(self, dt: float = FRANKA_CONTROL_PERIOD, n: int = 7) -> None:
        self.dt = dt
        self.max_torque = np.zeros(n)
        self.max_rate = np.zeros(n)
        self.ticks = 0
        self.violating_ticks = 0
        self.reset()

    def reset(self) -> None:
        self._tau = np.zeros_like(self.max_torque)

    def __call__(self, tau: np.ndarray) -> None:
        rate = np.abs(tau - self._tau) / self.dt
        np.maximum(self.max_torque, np.abs(tau), out=self.max_torque)
        np.maximum(self.max_rate, rate, out=self.max_rate)
        over = (np.abs(tau) > FRANKA_MAX_JOINT_TORQUE) | (rate > FRANKA_MAX_TORQUE_RATE)
        self.ticks += 1
        self.violating_ticks += int(over.any())
        self._tau = tau.copy()

    def report(self) -> dict[str, Any]:
        return {
            "ticks": self.ticks,
            "violating_ticks": self.violating_ticks,
            "violating_share": self.violating_ticks / max(self.ticks, 1),
            "max_torque": self.max_torque.tolist(),
            "max_torque_rate": self.max_rate.tolist(),
            "torque_limit": FRANKA_MAX_JOINT_TORQUE.tolist(),
            "torque_rate_limit": FRANKA_MAX_TORQUE_RATE,
            "within_limits": bool(np.all(self.max_torque <= FRANKA_MAX_JOINT_TORQUE)
                                  and np.all(self.max_rate <= FRANKA_MAX_TORQUE_RATE)),
        }


def franka_torque(model: Any, data: Any, law: Any, qdot_ref: np.ndarray, scratch: np.ndarray) -> np.ndarray:
    """``M(q) kv (qdot_ref - qdot) + c(q, qdot)`` on the arm's joints: the law without gravity and friction."""
    import mujoco

    scratch[:] = 0.0
    scratch[law.dof] = law.kv * (qdot_ref - data.qvel[law.dof])
    inertial = np.zeros(model.nv)
    mujoco.mj_mulM(model, data, inertial, scratch)
    gravity = model.opt.gravity.copy()
    model.opt.gravity[:] = 0.0  # mj_rne without gravity and without qacc: the Coriolis and centrifugal forces alone
    try:
        coriolis = np.zeros(model.nv)
        mujoco.mj_rne(model, data, 0, coriolis)
    finally:
        model.opt.gravity[:] = gravity
    return (inertial + coriolis)[law.dof]


class RateLimiter:
    """Clip a 1 kHz velocity command so that jerk, acceleration and velocity stay within the limits.

    Like libfranka's ``limitRate`` for joint velocities: from the last command's velocity and
    acceleration, the acceleration the new command asks for is clipped to the acceleration limit
    and to what still lets the jerk limit brake before the velocity limit (libfranka brakes
    ahead too), then to the jerk limit, then the velocity to its limit.
    """

    def __init__(self, dt: float = FRANKA_CONTROL_PERIOD, limits: Limits | None = None, n: int = 7) -> None:
        self.dt = dt
        self.limits = limits or Limits()
        self._v = np.zeros(n)
        self._a = np.zeros(n)

    def reset(self) -> None:
        self._v[:] = 0.0
        self._a[:] = 0.0

    def _braking_bound(self, room: np.ndarray) -> np.ndarray:
        j, dt = self.limits.jerk, self.dt
        return j * (-1.5 * dt + np.sqrt(2.25 * dt * dt + 2.0 * room / j))

    def __call__(self, v_desired: np.ndarray) -> np.ndarray:
        lim, dt = self.limits, self.dt
        a_desired = (v_desired - self._v) / dt
        # the acceleration may not exceed what still lets the jerk limit bring it to zero before the
        # velocity limit, as libfranka's limitRate brakes ahead: ramping a down by j dt per tick
        # covers a dt (1 + 2 + ... ) ~ a^2 / (2 j) + 1.5 a dt of velocity, which must fit the room left
        room_up = np.maximum(lim.velocity - self._v, 0.0)
        room_down = np.maximum(lim.velocity + self._v, 0.0)
        hi = np.minimum(lim.acceleration, self._braking_bound(room_up))
        lo = np.maximum(-lim.acceleration, -self._braking_bound(room_down))
        a = np.clip(a_desired, lo, hi)
        a = np.clip(a, self._a - lim.jerk * dt, self._a + lim.jerk * dt)  # jerk has the last word
        v = np.clip(self._v + a * dt, -lim.velocity, lim.velocity)
        self._a = (v - self._v) / dt
        self._v = v
        return v.copy()


def check(
    policy_spec: str,
    env_name: str | None = None,
    env_options: dict | None = None,
    episodes: int = 20,
    seed: int = 424242,  # policies.HELD_OUT_SEED, written out to keep this module's import light (tested equal)
    rate_limit: bool = False,
    perturbations: dict | None = None,
) -> dict[str, Any]:
    """Run ``episodes`` episodes at 1 kHz physics; success and the command statistics.

    ``perturbations``: a real cell's departures by name, as ``evaluate --perturb`` takes them
    (:mod:`rs_panda_grasp.perturbations`: latency, sensing errors, mass, friction).
    """
    import torch

    import rs_panda_grasp  # noqa: F401
    from rs_panda_grasp.gym_env import make_task, split_options
    from rs_panda_grasp.perturbations import Perturbations
    from rs_panda_grasp.policies import check_episode_counts, load
    from rs_panda_grasp.rollout import run_episode

    torch.set_num_threads(1)
    check_episode_counts(episodes)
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
    monitor = CommandMonitor()
    torques = TorqueMonitor()
    limiter = RateLimiter() if rate_limit else None
    law = env._law
    scratch = np.zeros(env.sim.model._model.nv)

    def hook(reference: np.ndarray) -> np.ndarray:
        command = limiter(reference) if limiter is not None else reference
        return monitor(command)

    def recording(compute: Any, model: Any) -> Any:
        def compute_and_record(data: Any, qdot_ref: np.ndarray) -> np.ndarray:
            torques(franka_torque(model, data, law, qdot_ref, scratch))
            return compute(data, qdot_ref)
        return compute_and_record

    results = []
    try:
        def on_start(task) -> None:
            nonlocal law
            law = task._law  # rebuilt at every reset
            law.reference_hook = hook
            law.compute = recording(law.compute, task.sim.model._model)  # the numpy path's per-tick torques
            monitor.reset()
            torques.reset()
            if limiter is not None:
                limiter.reset()

        for i in range(episodes):
            results.append(run_episode(env, perturb.wrap(policy, seed + i), seed + i, on_start=on_start).success)
    finally:
        law.reference_hook = None
        env.close()
    commands = monitor.report()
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
        "commands": commands,
        "within_limits": commands["velocity_ok"] and commands["acceleration_ok"] and commands["jerk_ok"],
        "torque_interface": torques.report(),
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
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    args = parser.parse_args(argv)
    try:
        result = check(args.policy, args.env, parse_env_options(args.env_option), args.episodes, args.seed, args.rate_limit,
                       parse_env_options(args.perturb, what="perturbation"))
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
    return 0 if result["within_limits"] and result["torque_interface"]["within_limits"] else 1


if __name__ == "__main__":
    sys.exit(main())
